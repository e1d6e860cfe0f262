# The main job: 3 robots in a generated 10 %-coverage 20 m x 20 m world, in real time.
extends: base
description: 3 robots, 10 % obstacle coverage, real time
