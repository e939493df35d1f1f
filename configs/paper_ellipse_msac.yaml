# Paper scale on one GPU: 45,000 episodes of 500 steps (22.5M env steps), MSAC on the ellipse path.
# Networks, learning rates and gamma as in the paper (sec. 5.4); thousands of copies instead of 4.
env:
  name: tray_balance
  trajectory: ellipse
algo:
  name: msac
  hidden_sizes: [256, 256]
  batch_size: 512
train:
  seed: 0
  num_envs: 2048
  total_env_steps: 22500000
  updates_per_step: 16
  learning_starts: 100000
  buffer_capacity: 2000000
  chunk_iterations: 250
  # the paper validates on 100 episodes every 2,000 episodes (1M env steps)
  eval_every: 1000000
  eval_episodes: 100
  # the paper also evaluates the unseen square and triangle while training (its Fig. 9): add
  # --set 'train.eval_trajectories=[square,triangle]' (off here, as in the timed runs)
  checkpoint_every: 5000000
