# C-MSAC's constraint level r0 (per-step lift reward the constraint demands; d = sum gamma^t r0),
# two seeds each, as one vmapped program on one GPU.
#   python train.py --config configs/sweep_r0.yaml --out runs/sweep-r0
env:
  name: tray_balance
  trajectory: ellipse
algo:
  name: cmsac
  hidden_sizes: [256, 256]
  batch_size: 512
train:
  num_envs: 1024
  total_env_steps: 22500000
  updates_per_step: 16
  learning_starts: 100000
  buffer_capacity: 1000000
  chunk_iterations: 250
  eval_every: 1000000
  eval_episodes: 100
  checkpoint_every: 5000000
sweep:
  algo.constraint_reward: [0.8, 0.85, 0.9, 0.95]
  seed: [0, 1]
