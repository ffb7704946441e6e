# The paper's ground experiment re-created (Liu et al., Table "Ground pose
# estimation performance"; ../docs/system.md). The paper's images and
# hand-labeled pixels are not available, so the labeled pixels below are
# SYNTHESIZED: each case's ground truth (the paper's compass orientation and
# measured position) projected through a stated camera
# (cameras/ground_study_1280x960_f700.yaml) onto the paper's station
# (layouts/paper_ring8.yaml, 8 lights on a 600 mm circle), plus a stated
# labeling noise of 0.5 px (seed 2018). The paper's Euler convention is not
# given; these ground truths are read in dockbench's (docs/frames.md).
# Regenerate the cases block with:
#   dockbench simulate --camera fixtures/cameras/ground_study_1280x960_f700.yaml \
#     --layout fixtures/layouts/paper_ring8.yaml --pose=0.0,4.5,-0.8,99.2,-73.6,3686.5 ... \
#     --sigma 0.5 --seed 2018 --format study-cases
# (the eight --pose values are the ground truths below), then rename pose1..8 to a..h.
camera: cameras/ground_study_1280x960_f700.yaml
layout: layouts/paper_ring8.yaml
noise_levels_px: [0, 3, 5]
trials: 1000
seed: 2018
solver: rpnp+refine
cases:
  - id: a
    pixels:
      0: [772.5862433, 464.5629318]
      1: [740.1302674, 544.1541139]
      2: [659.6918703, 577.6624774]
      3: [579.3967773, 547.2966235]
      4: [545.3100851, 467.3524808]
      5: [576.4152707, 385.8111167]
      6: [657.6645162, 350.7987552]
      7: [740.1094995, 383.5118866]
    ground_truth:
      yaw_pitch_roll_deg: [0.0, 4.5, -0.8]
      position_mm: [99.2, -73.6, 3686.5]
  - id: b
    pixels:
      0: [777.7636044, 643.6412215]
      1: [745.0130692, 730.8737205]
      2: [660.4433507, 766.1609589]
      3: [576.778624, 728.0686255]
      4: [545.0898564, 642.2858249]
      5: [579.459721, 559.5502356]
      6: [658.6937124, 526.9093109]
      7: [740.608696, 558.940646]
    ground_truth:
      yaw_pitch_roll_deg: [6.8, -9.2, -1.3]
      position_mm: [98.1, 839.8, 3598.1]
  - id: c
    pixels:
      0: [845.7478904, 271.5360612]
      1: [808.6055741, 358.3874314]
      2: [726.0320669, 393.5745693]
      3: [644.5682922, 363.3328312]
      4: [608.3477683, 279.9881785]
      5: [640.20374, 190.6310867]
      6: [724.8266725, 148.6307501]
      7: [811.0544074, 183.4247372]
    ground_truth:
      yaw_pitch_roll_deg: [2.7, 12.2, -1.2]
      position_mm: [435.8, -1036.2, 3553.8]
  - id: d
    pixels:
      0: [501.751617, 439.430898]
      1: [472.2729988, 530.6192158]
      2: [397.4738714, 566.7551757]
      3: [328.176295, 533.1812451]
      4: [297.9758644, 452.3396871]
      5: [322.6655653, 368.4666772]
      6: [390.883416, 324.8293265]
      7: [465.1566361, 352.2336751]
    ground_truth:
      yaw_pitch_roll_deg: [18.9, -0.4, -2.3]
      position_mm: [-1212.8, -167.8, 3453.7]
  - id: e
    pixels:
      0: [796.0698746, 409.01567]
      1: [778.0258425, 476.2440362]
      2: [729.7778049, 510.2812946]
      3: [673.5402245, 483.9303845]
      4: [647.0677983, 406.3127553]
      5: [670.7379539, 329.7068696]
      6: [727.1993364, 303.9896844]
      7: [777.3748092, 339.4266796]
    ground_truth:
      yaw_pitch_roll_deg: [-37.0, 1.9, -2.9]
      position_mm: [515.5, -422.3, 4098.4]
  - id: f
    pixels:
      0: [667.6469987, 404.8617283]
      1: [636.105789, 487.294883]
      2: [556.7815205, 527.6360884]
      3: [467.8945159, 492.6350061]
      4: [426.9055498, 395.3324683]
      5: [465.6517681, 301.5745241]
      6: [557.1106232, 271.9275637]
      7: [636.3756138, 318.0855898]
    ground_truth:
      yaw_pitch_roll_deg: [-28.3, 2.5, -1.2]
      position_mm: [-393.6, -374.2, 3307.9]
  - id: g
    pixels:
      0: [485.9681983, 406.5563512]
      1: [450.0405446, 497.7716927]
      2: [353.6267956, 541.1743724]
      3: [246.797574, 505.6419609]
      4: [197.4527409, 407.4890058]
      5: [237.0496847, 308.2807276]
      6: [341.9100626, 269.0773824]
      7: [443.4379204, 311.3143517]
    ground_truth:
      yaw_pitch_roll_deg: [-12.0, 2.6, -1.9]
      position_mm: [-1296.5, -327.8, 3102.0]
  - id: h
    pixels:
      0: [742.4707733, 286.9734765]
      1: [714.5690274, 369.8354674]
      2: [641.6117847, 407.612984]
      3: [564.6817708, 382.6762545]
      4: [522.0822595, 309.7221417]
      5: [538.8791065, 224.4194953]
      6: [613.7784383, 175.9194085]
      7: [700.020501, 203.7117217]
    ground_truth:
      yaw_pitch_roll_deg: [10.4, 22.8, -3.0]
      position_mm: [-59.8, -966.9, 3728.8]
