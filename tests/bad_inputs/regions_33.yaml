# 33 regions: one more than the transition system supports (kMaxRegions).
name: regions-33
workspace: {center: [0, 0, 0], radius: 26.109}
regions:
  - {name: r1, center: [22.6917, 4.3735, 0.2], radius: 1.0}
  - {name: r2, center: [21.4539, 8.5889, 0.2], radius: 1.0}
  - {name: r3, center: [19.4408, 12.4938, 0.2], radius: 1.0}
  - {name: r4, center: [16.7250, 15.9472, 0.2], radius: 1.0}
  - {name: r5, center: [13.4047, 18.8243, 0.2], radius: 1.0}
  - {name: r6, center: [9.5999, 21.0210, 0.2], radius: 1.0}
  - {name: r7, center: [5.4482, 22.4579, 0.2], radius: 1.0}
  - {name: r8, center: [1.0996, 23.0831, 0.2], radius: 1.0}
  - {name: r9, center: [-3.2888, 22.8741, 0.2], radius: 1.0}
  - {name: r10, center: [-7.5583, 21.8383, 0.2], radius: 1.0}
  - {name: r11, center: [-11.5546, 20.0132, 0.2], radius: 1.0}
  - {name: r12, center: [-15.1334, 17.4648, 0.2], radius: 1.0}
  - {name: r13, center: [-18.1651, 14.2852, 0.2], radius: 1.0}
  - {name: r14, center: [-20.5404, 10.5893, 0.2], radius: 1.0}
  - {name: r15, center: [-22.1732, 6.5106, 0.2], radius: 1.0}
  - {name: r16, center: [-23.0047, 2.1967, 0.2], radius: 1.0}
  - {name: r17, center: [-23.0047, -2.1967, 0.2], radius: 1.0}
  - {name: r18, center: [-22.1732, -6.5106, 0.2], radius: 1.0}
  - {name: r19, center: [-20.5404, -10.5893, 0.2], radius: 1.0}
  - {name: r20, center: [-18.1651, -14.2852, 0.2], radius: 1.0}
  - {name: r21, center: [-15.1334, -17.4648, 0.2], radius: 1.0}
  - {name: r22, center: [-11.5546, -20.0132, 0.2], radius: 1.0}
  - {name: r23, center: [-7.5583, -21.8383, 0.2], radius: 1.0}
  - {name: r24, center: [-3.2888, -22.8741, 0.2], radius: 1.0}
  - {name: r25, center: [1.0996, -23.0831, 0.2], radius: 1.0}
  - {name: r26, center: [5.4482, -22.4579, 0.2], radius: 1.0}
  - {name: r27, center: [9.5999, -21.0210, 0.2], radius: 1.0}
  - {name: r28, center: [13.4047, -18.8243, 0.2], radius: 1.0}
  - {name: r29, center: [16.7250, -15.9472, 0.2], radius: 1.0}
  - {name: r30, center: [19.4408, -12.4938, 0.2], radius: 1.0}
  - {name: r31, center: [21.4539, -8.5889, 0.2], radius: 1.0}
  - {name: r32, center: [22.6917, -4.3735, 0.2], radius: 1.0}
  - {name: r33, center: [23.1093, -0.0000, 0.2], radius: 1.0}
checks: {region_workspace_clearance: false}
agents:
  - {name: a1, model: ../../assets/models/paper_agent.urdf, start: r1, park: [-0.17, 0.0, 1.5707963267948966]}
