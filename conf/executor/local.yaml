# A local process pool; n_workers 1 runs in-process (deterministic, easy to debug).
kind: local
n_workers: 2
