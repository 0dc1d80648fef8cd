# yaml-language-server: $schema=../homebot.schema.json
# RoboCup@Home Receptionist (Stage I): two guests arrive at the door; the robot learns each one's
# name and favourite drink, leads them to the living room, introduces them and offers a seat.
# Scored per guest (name, drink, in the living room, seat offered) from the world's truth:
# `homebot eval receptionist` (sim/competitions.py); the second guest enters when the first is seated.
version: 1
name: receptionist
description: Welcome two guests, introduce them, offer them a seat.
blackboard:
  guest_name: {type: any, default: null}
  guest_drink: {type: any, default: null}
outcomes: [succeeded, failed]
initial: guests
states:
  guests:
    repeat:
      include: parts/guest.yaml
      remap: {guest_name: guest_name, guest_drink: guest_drink}
    times: 2
    transitions: {succeeded: done, else: sorry}
  done:
    skill: say
    params: {text: "All guests are seated."}
    transitions: {else: succeeded}
  sorry:
    skill: say
    params: {text: "I could not welcome every guest."}
    transitions: {else: failed}
