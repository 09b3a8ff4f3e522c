"""ROS-side helpers of the intent nodes: message conversion, rviz markers, parameters, the
per-message pipeline of the intent node and the REP-155 adapter's geometry.

The modules that need message classes import them from the Debian ROS packages (genpy messages
import without a master); none of them needs a running roscore, so they test under plain pytest.
"""
