# Verginis & Dimarogonas (IFAC 2017), Sec. 5, second experiment (Figs. 3-4): two agents and one
# object in two regions; each has a recurrence task over its own services. The transition system
# has 32 states by Remark 2's bound, 16 with one agent and one object per region, 8 reachable.
name: paper-