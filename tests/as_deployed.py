"""The real-time settings of deploy/config (tracker.toml, sim.toml) as
command-line overrides, for the cases that judge the loop as deployed:
SCHED_FIFO 80 for the programs' real-time threads (Cyclone's threads,
created after it, inherit it) and mlockall, so that no page of the programs
is paged out and faulted back in mid-flight (a major fault waits for the
disk, which the test suite's compiles keep busy). As root both apply;
without the privilege each program warns and runs as before."""

REALTIME = ["--set", "realtime.fifo_priority=80", "--set", "realtime.lock_memory=true"]
