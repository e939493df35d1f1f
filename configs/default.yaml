# What plain `python train.py` runs: C-MSAC on the randomized ellipse, sized for a 2-core CPU
# (about 5.5 minutes), with smaller networks and batches than the paper's GPU configs.
env:
  name: tray_balance
  trajectory: ellipse
algo:
  name: cmsac
  hidden_sizes: [64, 64]
  batch_size: 128
train:
  seed: 0
  num_envs: 32
  total_env_steps: 500000
  updates_per_step: 2
  learning_starts: 5000
  buffer_capacity: 200000
  chunk_iterations: 250
  eval_every: 50000
  eval_episodes: 20
  checkpoint_every: 100000
