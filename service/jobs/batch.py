"""Members of one sweep taken together: a worker that claims one member claims queued siblings too.

Each sibling (service.jobs.lease.claim_siblings) is claimed with the same conditional UPDATE as a
single run (``repository.claim``), so
a member is still held by exactly one attempt of one worker, its lease is renewed, and its results
are stored by its own fenced transaction. A member whose worker dies is re-queued alone when its
lease expires.

With a broker, a new sweep is sent as one message per group of members (:func:`message_groups`,
the same budget a worker claims by) rather than one per member: a message that a batch had made
idle still cost the broker's handling of it. The worker claims exactly the members its message
lists, each fenced by its attempt as above.
"""

from __future__ import annotations

from typing import Any

from service.jobs.queue import Job


def member_bytes(scenario: dict[str, Any]) -> int:
    """Engine buffer memory of a stored member scenario [bytes] (huge when it does not say)."""
    from engine.setup import buffer_bytes_for

    try:
        return buffer_bytes_for(
            float(scenario["duration_s"]),
            float(scenario["control"]["control_period_s"]),
            float(scenario["telemetry"]["sample_interval_s"]),
        )
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        return 2**62


def message_groups(members: list[tuple[Job, dict[str, Any]]], *, limit: int, budget_bytes: int) -> list[list[Job]]:
    """The jobs of a sweep's queued members (with their scenarios) cut into the groups one task takes.

    In member order, a group grows while it has fewer than ``limit`` members and their buffers, twice
    over, fit in ``budget_bytes`` (as a worker counts its siblings, ``sweep_batch_bytes``); a member
    too big for the budget is a group of its own.
    """
    groups: list[list[Job]] = []
    used = 0
    for job, scenario in members:
        need = 2 * member_bytes(scenario)
        if groups and len(groups[-1]) < max(1, limit) and used + need <= budget_bytes:
            groups[-1].append(job)
            used += need
        else:
            groups.append([job])
            used = need
    return groups
