# The same program as default.yaml, tiny, and evaluated on the square too: used by the tests (a
# couple of minutes at most on a 2-core CPU with an empty compilation cache, most of it compiling).
env:
  name: tray_balance
  trajectory: ellipse
  params:
    episode_length: 50
algo:
  name: cmsac
  hidden_sizes: [32, 32]
  batch_size: 32
  num_init_states: 8
train:
  seed: 0
  num_envs: 8
  total_env_steps: 1600
  updates_per_step: 1
  learning_starts: 400
  buffer_capacity: 4096
  chunk_iterations: 50
  eval_every: 800
  eval_episodes: 4
  eval_trajectories: [square]  # the tests' run also evaluates an unseen path while training
  checkpoint_every: 400
  keep_checkpoints: 5
