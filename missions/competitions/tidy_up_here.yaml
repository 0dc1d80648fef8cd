# yaml-language-server: $schema=../homebot.schema.json
# World Robot Summit Partner Robot Challenge, Tidy Up Here: objects lie in the wrong place; each is
# taken to the tidy-up place its category has in this home (the arena's location categories).
# The place to tidy is announced (`where`). Scored per object from the world's truth.
version: 1
name: tidy_up_here
description: Put every object at the announced place where it belongs.
inputs:
  where: {type: str, default: coffee table}
outcomes: [succeeded, failed]
initial: tidy
states:
  tidy:
    repeat:
      include: parts/tidy_one.yaml
      with: {where: $where}
    times: 3
    transitions: {succeeded: done, else: done}
  done:
    skill: say
    params: {text: "I have tidied up here."}
    transitions: {else: succeeded}
