"""Training of Generative GaitNet policies on the Rust environment (``gaitnet.VecEnv``).

Rust steps the environments in parallel with the GIL released; this package
batches the policy, computes PPO updates (``ppo``), fits the muscle
regression network (``muscle_net``), exports ONNX networks and CSN manifests
for the Rust runtime (``export``; int8 weights: ``quantize``), and drives training runs (``train``,
``cascade``), locally or with rollout workers on Ray (``rollout``).
"""
import os

# The environments' Rust threads and torch share the cores: idle OpenMP threads
# sleep instead of spinning, and numpy's BLAS (unused in the hot loop) keeps one
# thread. Measured on 2 cores: 1.3-2.5k environment control steps/s with these
# against 0.6-0.8k without. Set before torch and numpy load their libraries.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
