format: stripe-scene/1
image_size: [640, 486]
cameras:
  left:  { P: [225.92061658910194, -700.0, -225.9206165891019, 267.9206165891019, -323.50135239284543, 0.0, -666.448141268321, 418.96076785302944, 0.7071067811865476, 0.0, -0.7071067811865475, 0.7071067811865475],
           K: [700.0, 0.0, 319.5, 0.0, 700.0, 242.5, 0.0, 0.0, 1.0],
           dist: [0.0, 0.0, 0.0, 0.0, 0.0],
           R: [0.0, -1.0, -0.0, -0.7071067811865475, 0.0, -0.7071067811865476, 0.7071067811865476, 0.0, -0.7071067811865475],
           t: [0.06, 0.35355339059327384, 0.7071067811865475] }
  right: { P: [225.92061658910194, -700.0, -225.9206165891019, 183.9206165891019, -323.50135239284543, 0.0, -666.448141268321, 418.96076785302944, 0.7071067811865476, 0.0, -0.7071067811865475, 0.7071067811865475],
           K: [700.0, 0.0, 319.5, 0.0, 700.0, 242.5, 0.0, 0.0, 1.0],
           dist: [0.0, 0.0, 0.0, 0.0, 0.0],
           R: [0.0, -1.0, -0.0, -0.7071067811865475, 0.0, -0.7071067811865476, 0.7071067811865476, 0.0, -0.7071067811865475],
           t: [-0.06, 0.35355339059327384, 0.7071067811865475] }
table: { z: 0.0 }
images:
  stripes: { left: stripes_left.png, right: stripes_right.png }
  ambient: { left: ambient_left.png, right: ambient_right.png }
laser:
  - { t: 0.4, pointer_off: { left: laser_off_l0.png, right: laser_off_r0.png },
              pointer_on:  { left: laser_on_l0.png, right: laser_on_r0.png } }
  - { t: 0.6, pointer_off: { left: laser_off_l1.png, right: laser_off_r1.png },
              pointer_on:  { left: laser_on_l1.png, right: laser_on_r1.png } }
  - { t: 1.4, pointer_off: { left: laser_off_l2.png, right: laser_off_r2.png },
              pointer_on:  { left: laser_on_l2.png, right: laser_on_r2.png } }
  - { t: 1.6, pointer_off: { left: laser_off_l3.png, right: laser_off_r3.png },
              pointer_on:  { left: laser_on_l3.png, right: laser_on_r3.png } }
