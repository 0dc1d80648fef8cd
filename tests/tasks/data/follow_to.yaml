# "follow Morgan to the hallway": the robot follows, then steps into the room the person walked to.
version: 1
name: follow_to
tasks:
  - id: t1
    kind: follow
    args: {person: Morgan, to: hallway}
policy: {on_failure: abort}
tasks_dir: ../../../missions/tasks
