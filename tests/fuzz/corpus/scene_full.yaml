format: stripe-scene/1
image_size: [64, 48]
cameras:
  left:  { P: [74.37412368237173, -0.03464242346742541, 43.5981768699308, 26.864999999999995, -2.2073222875404177, 80.83560221253386, 20.808622449742302, 18.0525, -0.15523535961640786, 0.03231217909369567, 0.9873489282958591, 0.7],
           K: [80.25, 0.0, 31.5, 0.0, 80.125, 23.5, 0.0, 0.0, 1.0],
           dist: [0.1, -0.05, 0.001, -0.002, 1.0e-20],
           R: [0.9877138630565554, -0.013114966541044723, 0.15572193929733638, 0.017980763350329703, 0.9993917753988394, -0.02987928068905318, -0.15523535961640786, 0.03231217909369567, 0.9873489282958591],
           t: [0.06, 0.02, 0.7] }
  right: { P: [80.25, 0.0, 31.5, 12.419999999999998, 0.0, 80.125, 23.5, 16.45, 0.0, 0.0, 1.0, 0.7] }
table: { z: 0.0 }
images:
  stripes: { left: "on", right: "a b:c\x09.png" }
  ambient: { left: ambient_left.png, right: ambient_right.png }
laser:
  - { t: 0.4, pointer_off: { left: laser_off_l0.png, right: laser_off_r0.png },
              pointer_on:  { left: laser_on_l0.png, right: laser_on_r0.png } }
  - { t: 0.3333333333333333, pointer_off: { left: laser_off_l1.png, right: laser_off_r1.png },
                             pointer_on:  { left: laser_on_l1.png, right: laser_on_r1.png } }
