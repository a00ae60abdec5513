"""The bound on a hot-standby failover's command gap, from the run's own figures.

A failover loses at most the command of the sample in flight at the kill, so
the longest gap between commands spans two periods. Command k arrives at
send_k + rtt_k, with send_k = scheduled_k + lateness_k, so

    gap = 2 dt + (lateness_k+2 - lateness_k) + (rtt_k+2 - rtt_k)
        <= 2 dt + max lateness + max round trip

with both maxima measured by the sim in the same run (its summary), so the
check holds on a loaded machine and still fails when a second period is lost.
"""


def two_period_gap_bound_s(summary, dt_s):
    """2 dt plus the sim's largest publish lateness and round trip [s]."""
    late = summary.get("publish_lateness", {}).get("max_ns", 0.0)
    return 2 * dt_s + (late + summary["round_trip"]["max_ns"]) / 1e9
