format: stripe-scene/1
image_size: [640, 486]            # width, height in pixels
cameras:
  left:  { P: [800, 0, 320, 0, 0, 800, 243, 0, 0, 0, 1, 0] }
  right: { P: [800, 0, 320, -96, 0, 800, 243, 0, 0, 0, 1, 0] }
table: { z: 0.0 }
images:
  stripes: { left: stripes_left.png, right: stripes_right.png }   # projector on
  ambient: { left: ambient_left.png, right: ambient_right.png }   # optional: projector off
laser:
  - { t: 0.40, off: { left: laser_off_l0.png, right: laser_off_r0.png },
               on:  { left: laser_on_l0.png,  right: laser_on_r0.png } }
