# Injected errors for the completion-time experiments (seed §4.10 Eq. 3): a seeded per-motion
# failure probability, applied to the controller's primitives by the workcell runner. No Bullet.
tp_library(tp_faults SOURCES fault_injector.cpp PUBLIC_DEPS tp_control tp_scenario)
