rules:
  episode_ends_when: [all_done]
