rules:
  collision_reward_to: nobody
