"""A random episode of the workcell case study in the PettingZoo parallel API (trains nothing).
    PYTHONPATH=build/release/python python3 examples/random_episode.py"""
import rarl

env = rarl.parallel_env()  # the built-in case study; rarl.parallel_env("tasks/gearbox_assembly.yaml") for an assembly
observations, infos = env.reset(seed=42)
returns = {agent: 0.0 for agent in env.possible_agents}
steps = 0
while env.agents:  # an agent that is done leaves env.agents
    actions = {agent: env.action_space(agent).sample() for agent in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
    for agent, reward in rewards.items():
        returns[agent] += reward
    steps += 1
print(f"{steps} steps; returns: robot {returns['robot']:.1f}, human {returns['human']:.1f}")
print(env.observation_space("robot"), env.action_space("robot"))
