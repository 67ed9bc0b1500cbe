# Verginis & Dimarogonas (IFAC 2017), Sec. 5, first experiment (Fig. 2): three simultaneous actions
# under the control law (6): a1 transports o1 from pi1 to pi2 while a2 goes from pi2 to pi1 a# Verginind a3
# from pi3 to pi4. All three paths cross near the s & Dimarogonas (IFAC 2017), Sec.origin. 5
,