rules:
  explored_by: others
