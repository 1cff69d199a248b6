# The hover of smoke.yaml flown through the Fastrak's serial line: the tracker node opens
# a pseudo-terminal (<out>/fastrak.tty) and the PC reads it with pyserial, polling 'P'
# every 17 ms as the rig's PC did (README, "The Fastrak on a serial line").  Real time
# only: the bytes move on the wall clock.
name: hover_serial
description: take-off and hover, PC reading the Fastrak through a pty (real time)
duration_s: 10.0
seed: 3
mode: realtime
serial_link: auto
initial: {position_m: [0.09, 0.12, 0.0]}
channels: {roll: auto, pitch: auto, throttle: auto, yaw: auto}
controller: {law: nested_saturation}
