env:
  name: tray_balance
  trajectory: ellipse
  params: {}
algo:
  name: cmsac
  hidden_sizes:
  - 256
  - 256
  actor_lr: 0.0003
  critic_lr: 0.0003
  alpha_lr: 0.0003
  gamma: 0.99
  tau: 0.005
  init_alpha: 0.1
  target_entropy: null
  batch_size: 512
  constraint_reward: 0.9
  constraint_horizon: null
  num_init_states: 40
  critic_update: all
  actor_critics: updated
  soft_constraint_critics: false
  violated_choice: first
  msac_weights:
  - 0.85
  - 0.16
  msac_bias: -0.1
  matmul_precision: default
  network_kernel: xla
  critic_inputs: per_critic
train:
  seed: 0
  num_envs: 2048
  total_env_steps: 22500000
  updates_per_step: 16
  learning_starts: 100000
  buffer_capacity: 2000000
  chunk_iterations: 250
  eval_every: 1000000
  eval_episodes: 100
  eval_trajectories:
  - square
  - triangle
  checkpoint_every: 5000000
  keep_checkpoints: 3
  keep_best: true
  update_unroll: 1
  devices: null
  run_devices: null
sweep:
  axes: {}
