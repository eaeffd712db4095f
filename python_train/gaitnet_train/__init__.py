"""Training of Generative GaitNet policies on the Rust environment (``gaitnet.VecEnv``).

Rust steps the environments in parallel with the GIL released; this package
batches the policy, computes PPO updates (``ppo``), fits the muscle
regression network (``muscle_net``), exports ONNX networks and CSN manifests
for the Rust runtime (``export``; int8 weights: ``quantize``), and drives training runs (``train``,
``cascade``), locally or with rollout workers on Ray (``rollout``).
"""
