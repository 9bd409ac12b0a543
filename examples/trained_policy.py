"""A trained robot of a run folder playing a gearbox episode against the cooperative human, in
the Gymnasium API, and deciding a batch of 256 games at once.
    rarl train --task tasks/gearbox_assembly.yaml --set train.human=worst-case --set train.total_steps=100000 --out runs/gearbox-robust
    PYTHONPATH=build/release/python python3 examples/trained_policy.py runs/gearbox-robust"""
import sys

import rarl

policy = rarl.load_policy(sys.argv[1] if len(sys.argv) > 1 else "runs/gearbox-robust")
env = rarl.env(policy.task, human="cooperative")
obs, info = env.reset(seed=1)
while True:
    action = policy.act(obs)  # greedy, within obs["action_mask"], as `rarl eval --greedy` decides
    obs, reward, terminated, truncated, info = env.step(action)
    if terminated or truncated:
        break
print(f"assembled at t = {info['t']}" if terminated else "cut off at max_time")

games = rarl.VecGame(policy.task, num_games=256, human="cooperative")  # the robot's slot only
actions = policy.act(games.observations[:, 0], games.action_masks[:, 0])  # one forward pass
print(f"first actions of 256 games: {sorted(set(actions.tolist()))}")
