# The thesis's system (thesis.yaml) on the lockstep clock (lockstep.yaml): the
# profile of the chapter-5 study `./usar trials` (trials/config/thesis.yaml).
extends: [lockstep, thesis]
description: "the thesis's system on the lockstep clock (the thesis study)"
