# Every robot's reservation, latched on `reserved_paths` and republished when
# any of them changes.

Header header         # stamp: when published
ReservedPath[] paths  # one per robot, by robot id
