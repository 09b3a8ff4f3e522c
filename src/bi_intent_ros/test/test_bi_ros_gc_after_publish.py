"""CollectAfterPublish: the GC pass that is coming due runs when the node calls it, with the
generation CPython's automatic rule would pick; nothing below the limit or with the GC off."""
import gc

import pytest

from bi_intent.ros.gc_after_publish import CollectAfterPublish


@pytest.fixture
def gc_state():
    """A known threshold, and the passes that run (generation per pass) recorded."""
    before, enabled = gc.get_threshold(), gc.isenabled()
    seen = []

    def cb(phase, info):
        if phase == "start":
            seen.append(info["generation"])
    gc.collect()
    gc.set_threshold(100000, 3, 2)      # the automatic passes out of the way of the test
    gc.callbacks.append(cb)
    yield seen
    gc.callbacks.remove(cb)
    gc.set_threshold(*before)
    (gc.enable if enabled else gc.disable)()


def _allocate(n):
    return [[] for _ in range(n)]         # lists are tracked: each counts for generation 0


def test_nothing_below_the_limit(gc_state):
    collect = CollectAfterPublish(0.5)
    gc.set_threshold(1000, 3, 2)
    gc.collect()
    gc_state.clear()
    keep = _allocate(100)
    assert collect() is None and gc_state == []
    del keep


def test_the_due_generation_is_collected(gc_state):
    collect = CollectAfterPublish(0.5)
    gc.set_threshold(1000, 3, 2)
    gens = []
    for _ in range(8):
        gc.set_threshold(100000, 3, 2)
        keep = _allocate(700)                # past half of 1000, below the automatic 1000
        gc.set_threshold(1000, 3, 2)
        gens.append(collect())
        del keep
    assert gens[:6] == [0, 0, 1, 0, 0, 2]    # generation 1 every 3rd pass, 2 every 2nd of those
    assert gc_state[:6] == gens[:6]          # what ran is what it said
    assert collect.passes[0] >= 4 and collect.passes[1] >= 1 and collect.passes[2] >= 1


def test_nothing_while_the_gc_is_disabled(gc_state):
    collect = CollectAfterPublish(0.5)
    gc.set_threshold(1000, 3, 2)
    gc.disable()
    keep = _allocate(900)
    assert collect() is None and gc_state == []
    del keep


@pytest.mark.parametrize("bad", [0.0, -1.0, 1.5])
def test_the_fraction_is_checked(bad):
    with pytest.raises(ValueError, match="fraction"):
        CollectAfterPublish(bad)
