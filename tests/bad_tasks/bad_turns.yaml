rules:
  turns: sequential
