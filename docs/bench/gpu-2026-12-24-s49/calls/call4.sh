# Session 49, call 4. Carry .whl; timeout 590; an H100.
# A paper-scale sweep over 16 seeds as one vmapped program, timed as a user runs it, with the program that
# moves fewer bytes (algo.critic_inputs=per_critic_selected, XLA's dot merger off), through session 12's seeds.sh.
export XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=0
L=${L:-555} S='[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15]' bash docs/bench/gpu-2026-12-15-s12/calls/seeds.sh \
  selected16:configs/paper_ellipse_cmsac.yaml:algo.critic_inputs=per_critic_selected
