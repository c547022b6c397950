"""How a symrl process uses the machine it runs on, apart from the symmetry maths and the
experiment machinery: CPU affinity (cores), transparent huge pages (hugepages), jax's persistent
compile cache (compile_cache), a CPU-time limit on exact work that data can trigger
(cpu_limit) and the wall clock that a run's parts are timed by (timing)."""
