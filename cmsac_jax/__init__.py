"""cmsac_jax: constrained multi-agent soft actor-critic (C-MSAC) and MSAC in JAX.

The library knows nothing of any particular task: it meets environments only through the
multi-agent env contract described in docs/env_contract.md.
"""
