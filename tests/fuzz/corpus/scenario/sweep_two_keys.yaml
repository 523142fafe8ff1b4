name: fuzz_seed_sweep
plant: {dof: 1, M: 10, D: 25, K: 0}
controller: {type: ncgt, alpha: 0.5}
human: {model: ideal, noise: {std: 0.2, kind: ou, tau: 0.1, seed: 4}, delay: 0.01, lag: 0.05}
sim: {engine: linear, duration: 2, dt: 0.001, output_dt: 0.01}
metrics: {windows: [1, 2]}
sweep: {controller.alpha: [0.2, 0.5], weights.Rr: [5e-5, 1e-3]}
