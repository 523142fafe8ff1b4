# scenarios/ur5/six_dof.yaml with full 6x6 admittance matrices (written as lists of rows):
# translation and rotation coupled in M, D and K, e.g. a push along x also turns the handle
# about z (M[0][5]). K > 0 pulls the handle back towards its start pose. Same targets.
extends: six_dof.yaml
name: ur5_six_dof_coupled
description: "UR5 in MuJoCo, 6-DOF admittance with coupled M, D, K, ideal human"
plant:
  dof: 6
  M: [[10,   1,    0,     0,     0,     0.2 ],
      [1,    10,   0,     0,     0,     0   ],
      [0,    0,    10,    0,    -0.15,  0   ],
      [0,    0,    0,     0.5,   0,     0.05],
      [0,    0,   -0.15,  0,     0.5,   0   ],
      [0.2,  0,    0,     0.05,  0,     0.5 ]]
  D: [[25,   2.5,  0,     0,     0,     0.5  ],
      [2.5,  25,   0,     0,     0,     0    ],
      [0,    0,    25,    0,    -0.375, 0    ],
      [0,    0,    0,     1.25,  0,     0.125],
      [0,    0,   -0.375, 0,     1.25,  0    ],
      [0.5,  0,    0,     0.125, 0,     1.25 ]]
  K: [[20,   0,    4,     0,     0,     0  ],
      [0,    20,   0,     0,     0,     0.5],
      [4,    0,    20,    0,     0,     0  ],
      [0,    0,    0,     2,     0,     0  ],
      [0,    0,    0,     0,     2,     0  ],
      [0,    0.5,  0,     0,     0,     2  ]]
