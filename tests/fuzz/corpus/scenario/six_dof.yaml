name: fuzz_seed_6dof
plant: {dof: 6, M: 10, D: 25, K: 0}
task: {z0: 0, ref_h: [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], ref_r: [0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}
weights: {Qhh: 1, Qrr: 1, Rh: 5e-4, Rr: 5e-4}
sim: {engine: mujoco, duration: 1, dt: 0.002, axis: y}
