"""Why a plan failed, as a code a caller can branch on (the reason text stays for people).

``PlanResult.code`` is ``PlanFailure.NONE`` on success and one of the others on failure. The
values are the integers of ``bi_msgs/PlanTrajectory``'s response field ``code`` (constants of
the same names there), so an executive behind the service sees the same codes as one calling
the library.

    r = planner.plan(start, goal, spheres)
    if r.code is PlanFailure.START_IN_COLLISION_PERSON:   # the person reached into the arm
        ...
    if r.code.retry_may_help:                            # the person may move away
        ...
"""

import enum


class PlanFailure(enum.IntEnum):
    NONE = 0                         # success
    BAD_INPUT = 1                    # NaN, wrong joint count, bad warm start, bad request field
    START_OUT_OF_LIMITS = 2          # start outside the joint limits
    GOAL_OUT_OF_LIMITS = 3           # goal outside the joint limits ("goal unreachable")
    BAD_OBSTACLE = 4                 # a sphere/box that cannot be used, an unknown static name
    START_IN_COLLISION_PERSON = 5    # the person's obstacle encloses/touches the start
    START_IN_COLLISION_STATIC = 6    # the start penetrates the table, an object or a box
    START_SELF_COLLISION = 7
    GOAL_IN_COLLISION_PERSON = 8
    GOAL_IN_COLLISION_STATIC = 9     # goal unreachable
    GOAL_SELF_COLLISION = 10
    TIMEOUT = 11                     # the time limit ended the search with no verified path
    NO_VERIFIED_PATH = 12            # every initialisation tried, none passed the dense check

    @property
    def endpoint(self):
        """'start', 'goal' or None: which endpoint the failure is about."""
        name = self.name
        if name.startswith("START_"):
            return "start"
        if name.startswith("GOAL_"):
            return "goal"
        return None

    @property
    def involves_person(self):
        return self in (PlanFailure.START_IN_COLLISION_PERSON, PlanFailure.GOAL_IN_COLLISION_PERSON)

    @property
    def retry_may_help(self):
        """True where the same request may succeed later or with more time (the person moves,
        the search gets longer); False for input that stays wrong."""
        return self in (PlanFailure.START_IN_COLLISION_PERSON, PlanFailure.GOAL_IN_COLLISION_PERSON,
                        PlanFailure.TIMEOUT, PlanFailure.NO_VERIFIED_PATH)


def in_collision(label, kind):
    """The code of an endpoint ('start'/'goal') in collision of kind 'person'/'static'/'self'."""
    key = {"person": "IN_COLLISION_PERSON", "static": "IN_COLLISION_STATIC", "self": "SELF_COLLISION"}[kind]
    return PlanFailure[f"{label.upper()}_{key}"]


def out_of_limits(label):
    return PlanFailure[f"{label.upper()}_OUT_OF_LIMITS"]
