"""What the package's rospy tests share: ROS's Python modules on sys.path (the python3 on PATH
may be a build without them; catkin's prefixes have them), the `copycat` executable of the
devel space, and a `rosbag record` started and stopped as a user does.

Import it before rospy:  import ros_test_util  # noqa: F401"""
import os
import signal
import subprocess
import sys
import time
import xmlrpc.client

for _prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
    _path = os.path.join(_prefix, "lib", "python3", "dist-packages")
    if _prefix and os.path.isdir(_path) and _path not in sys.path:
        sys.path.insert(0, _path)


def copycat():
    """The devel space's copycat executable (else the one on PATH)."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        exe = os.path.join(prefix, "lib", "copycat_imitation", "copycat")
        if os.access(exe, os.X_OK):
            return exe
    return "copycat"


def connected_topics(node, caller):
    """The topics `node` has a live inbound connection on (its bus info)."""
    import rosgraph
    try:
        uri = rosgraph.Master(caller).lookupNode(node)
        code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo(caller)
    except Exception:  # not up yet
        return set()
    # [id, destination, direction, transport, topic, connected, ...]
    return {c[4] for c in info if code == 1 and c[2] == "i" and c[5]}


def start_recorder(path, name, topics):
    """`rosbag record -O path topics` as node `name`, in its own process group."""
    return subprocess.Popen(["rosbag", "record", "-O", path, "--tcpnodelay", "__name:=" + name] + list(topics),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)


def stop_group(proc, sig=signal.SIGINT, timeout=60):
    """SIGINT to a process group, then wait until every process of it has exited (`rosbag
    record` runs the recorder as a child: the bag is closed, renamed from .active, only then)."""
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        return
    proc.wait(timeout=timeout)
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
