"""Python's cyclic garbage collector run where it costs a node no latency: after a message's
outputs are out, instead of inside the callback of whichever message happens to allocate past
the generation-0 threshold.

Measured in intent_node at 30 Hz (instrumented, 30 s, /tmp, 2026-12-21): about one generation-0
pass every 75 messages (0.11-0.18 ms each) and a generation-1 pass of 0.8 ms at 29 s; half of
them fell inside a callback before its posterior was published. `CollectAfterPublish()`, called
once a message's outputs are sent, runs the pass that is coming due (generation 0 from half the
automatic threshold on, an older generation when its own count says it is due, as CPython's
automatic rule does), so the automatic one is not reached by a message's own allocations.
"""
import gc


class CollectAfterPublish:
    def __init__(self, fraction=0.5):
        if not 0 < fraction <= 1:
            raise ValueError(f"fraction must be in (0, 1], got {fraction}")
        self.fraction = float(fraction)
        self.passes = [0, 0, 0]            # collections run here, per generation

    def __call__(self):
        """Collect now if generation 0 has reached `fraction` of its threshold: -> the generation
        collected, or None. Nothing is collected while the GC is disabled."""
        if not gc.isenabled():
            return None
        t0, t1, t2 = gc.get_threshold()
        c0, c1, c2 = gc.get_count()
        if t0 <= 0 or c0 < self.fraction * t0:
            return None
        gen = 0
        if c1 + 1 >= t1:                    # this pass would make generation 1 due
            gen = 1
            if c2 + 1 >= t2:
                gen = 2
        gc.collect(gen)
        self.passes[gen] += 1
        return gen
