"""Reading nasmc telemetry: lcm-logger event logs of nasmc.telemetry_t,
rosbag bags of nasmc_node's ~state, nasmc_sim --csv files and live LCM
traffic, as rows (field name -> number), and the lcm-gen Python class of the
type. Used by nasmc-plot; needs only the standard library (Debian has no LCM
Python binding), and python3-rosbag for bags."""

import csv
import importlib.util
import os
import re
import select
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time

LOG_SYNC = 0xEDA1DA01
LOG_HEADER = struct.Struct(">IqqII")  # sync, event number, utime, lengths
UDPM_SHORT_MAGIC = 0x4C433032  # "LC02": a message in one datagram
UDPM_FRAGMENT_MAGIC = 0x4C433033  # "LC03": one fragment of a larger one
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
SCRIPT_DIR = os.path.dirname(os.path.realpath(__file__))


# --------------------------------------------------------------------------
# The message type: the lcm-gen Python class (it needs only struct).

def _lcm_file_dirs():
    return [
        os.environ.get("NASMC_LCMTYPES_DIR", ""),
        os.path.join(SCRIPT_DIR, "..", "lcmtypes"),  # source tree
        os.path.join(SCRIPT_DIR, "..", "..", "share", "nasmc", "lcmtypes"),
    ]


def _generated_dirs():
    return [
        os.environ.get("NASMC_LCMTYPES_PYTHON", ""),
        os.path.join(SCRIPT_DIR, "..", "..", "share", "nasmc", "lcmtypes",
                     "python"),  # installed beside lib/nasmc
    ]


def load_telemetry_type(types_dir=None):
    """The telemetry_t class: from types_dir, the build's generated Python,
    or, failing those, lcm-gen run now on the package's .lcm file."""
    candidates = [types_dir] if types_dir else _generated_dirs()
    for d in candidates:
        path = os.path.join(d or "", "nasmc", "telemetry_t.py")
        if d and os.path.isfile(path):
            return _import_file(path)
    if types_dir:
        sys.exit("nasmc-plot: no nasmc/telemetry_t.py under %s" % types_dir)
    for d in _lcm_file_dirs():
        source = os.path.join(d or "", "telemetry_t.lcm")
        if d and os.path.isfile(source):
            break
    else:
        sys.exit("nasmc-plot: telemetry_t.lcm not found; give --types-dir")
    if shutil.which("lcm-gen") is None:
        sys.exit("nasmc-plot: lcm-gen not found (install liblcm-bin)")
    out = tempfile.mkdtemp(prefix="nasmc-lcmtypes-")
    try:
        subprocess.run(["lcm-gen", "--python", "--ppath", out, source],
                       check=True, stdout=subprocess.DEVNULL)
        return _import_file(os.path.join(out, "nasmc", "telemetry_t.py"))
    finally:
        shutil.rmtree(out, ignore_errors=True)


def _import_file(path):
    # Loaded under a name of its own: "nasmc" may already be the ROS
    # package's Python module (messages) on sys.path.
    spec = importlib.util.spec_from_file_location("nasmc_lcm_telemetry_t",
                                                  path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.telemetry_t


def flatten(message):
    """Field name -> number, arrays as name0, name1 and name0_4 (row 0,
    column 4), in message order."""
    row = {}
    for name in message.__slots__:
        value = getattr(message, name)
        if isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                if isinstance(item, (list, tuple)):
                    for j, sub in enumerate(item):
                        row["%s%d_%d" % (name, i, j)] = sub
                else:
                    row["%s%d" % (name, i)] = item
        else:
            row[name] = value
    return row


# --------------------------------------------------------------------------
# Inputs.

def read_event_log(path):
    """Yields (channel, data) of every event of an lcm-logger log. A torn
    last event (logger stopped mid-write) ends the log quietly."""
    with open(path, "rb") as f:
        while True:
            header = f.read(LOG_HEADER.size)
            if len(header) < LOG_HEADER.size:
                return
            sync, _, _, channel_len, data_len = LOG_HEADER.unpack(header)
            if sync != LOG_SYNC:
                raise ValueError("%s: bad event sync 0x%08x at byte %d"
                                 % (path, sync, f.tell() - LOG_HEADER.size))
            channel = f.read(channel_len)
            data = f.read(data_len)
            if len(channel) < channel_len or len(data) < data_len:
                return
            yield channel.decode("utf-8", "replace"), data


def is_event_log(path):
    with open(path, "rb") as f:
        head = f.read(4)
    return len(head) == 4 and struct.unpack(">I", head)[0] == LOG_SYNC


def records_from_log(path, telemetry_t, channel_filter, stats):
    for channel, data in read_event_log(path):
        if channel_filter and not channel_filter.fullmatch(channel):
            continue
        try:
            message = telemetry_t.decode(data)
        except (ValueError, struct.error):
            stats["skipped"] += 1  # another type, or a damaged event
            continue
        row = flatten(message)
        row["channel"] = channel
        yield row


# --------------------------------------------------------------------------
# rosbag bags (launch/record.launch): nasmc/ControllerState of ~state.

BAG_MAGIC = b"#ROSBAG V2.0\n"
STATE_TYPE = "nasmc/ControllerState"
STATE_MODE_RUNNING = 1  # ControllerState.MODE_RUNNING: a step was taken

# ControllerState fields -> telemetry_t names, where both mean the same value
# of the same step; arrays become name0, name1 ... as flatten() names them.
STATE_AS_TELEMETRY = {
    "status": "status", "step": "controller_steps",
    "reference": "ref_point", "control_point": "point",
    "pose_error": "pose_error", "speed": "x", "x_ref": "x_ref", "e": "e",
    "s": "S", "u": "u", "f_hat": "f_hat", "g_hat": "g_hat",
    "delta_hat": "delta_hat", "max_accel": "max_accel",
    "accel_limit": "accel_limit", "delay_steps": "delay_steps",
    "reference_lag": "reference_lag",
    "f_structure": "f_structure", "adaptation_law": "adaptation_law",
}
# Kept under their own names: the telemetry has no such field, or one that
# means something else (reference_rate there is the governor's request, on
# ~state the rate the reference clock applied). position_error is left out:
# nasmc-plot reads that name as the CSV's error on the true pose.
STATE_OWN_FIELDS = ("trajectory_time", "odometry_age", "max_speed")
STATE_RENAMED = {"reference_rate": "applied_reference_rate",
                 "weight_norm_f": "weight_norm0",
                 "weight_norm_g": "weight_norm1",
                 "weight_norm_delta": "weight_norm2"}
NETWORK_NEURONS = 5  # ControllerState's w_f, w_delta: 2 x 5, channel-major


def is_bag(path):
    with open(path, "rb") as f:
        return f.read(len(BAG_MAGIC)) == BAG_MAGIC


def _open_bag(path):
    try:
        import rosbag
    except ImportError:
        sys.exit("nasmc-plot: %s is a rosbag bag: reading it needs "
                 "python3-rosbag (scripts/install-deps)" % path)
    try:
        return rosbag.Bag(path)
    except rosbag.ROSBagException as exc:
        # An unindexed bag (recorder killed): `rosbag reindex` repairs it.
        sys.exit("nasmc-plot: %s: %s (a bag whose recording was cut off: "
                 "try `rosbag reindex`)" % (path, exc))


def state_row(message):
    """One ~state message of a control step -> a row named like the
    telemetry's; utime is the header stamp in whole microseconds, truncated
    as nasmc_node truncates the telemetry's. Fields a bag of an older
    ControllerState lacks (the weights) are left out."""
    row = {"utime": message.header.stamp.to_nsec() // 1000,
           "controller": message.controller}
    for field, name in STATE_AS_TELEMETRY.items():
        if hasattr(message, field):
            _put(row, name, getattr(message, field))
    for field in STATE_OWN_FIELDS:
        _put(row, field, getattr(message, field))
    for field, name in STATE_RENAMED.items():
        row[name] = getattr(message, field)
    for field, name in (("w_f", "Wf"), ("w_delta", "Wdelta")):
        if not hasattr(message, field):
            continue
        values = list(getattr(message, field))
        for i in range(2):
            for j in range(NETWORK_NEURONS):
                row["%s%d_%d" % (name, i, j)] = values[NETWORK_NEURONS * i + j]
    if hasattr(message, "w_g"):
        _put(row, "Wg", message.w_g)
    return row


def _put(row, name, value):
    if isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            row["%s%d" % (name, i)] = item
    else:
        row[name] = value


def records_from_bag(path, channel_filter, stats):
    """Rows of every nasmc/ControllerState topic of a bag (the channel is
    the topic), one per control step: ~state messages of periods without a
    step (idle, waiting, odometry fault) are counted in stats["no_step"].
    sequence is the message's index on its topic, as the telemetry counts
    every sample offered."""
    bag = _open_bag(path)
    try:
        topics = bag.get_type_and_topic_info().topics
        state_topics = sorted(
            t for t, info in topics.items() if info.msg_type == STATE_TYPE
            and (channel_filter is None or channel_filter.fullmatch(t)))
        if not state_topics:
            print("nasmc-plot: %s: no %s topic (topics: %s)"
                  % (path, STATE_TYPE, ", ".join(sorted(topics)) or "none"),
                  file=sys.stderr)
            return
        counts = {}
        for topic, message, _ in bag.read_messages(topics=state_topics):
            sequence = counts.get(topic, 0)
            counts[topic] = sequence + 1
            if message.mode != STATE_MODE_RUNNING:
                stats["no_step"] = stats.get("no_step", 0) + 1
                continue
            row = state_row(message)
            if "Wg0" not in row and not stats.get("old_state"):
                stats["old_state"] = 1
                print("nasmc-plot: %s: %s is an older ControllerState "
                      "without the weights: no weights figure" % (path, topic),
                      file=sys.stderr)
            row["sequence"] = sequence
            row["channel"] = topic
            yield row
    finally:
        bag.close()


# nasmc_sim --csv columns -> telemetry field names. Any other column named
# like a flattened telemetry field (x0, S1, Wf0_3 ...) is read as it is.
CSV_COLUMNS = {
    "controller": "run_label", "step": "sequence", "time": "t",
    "x": "pose0", "y": "pose1", "psi": "pose2",
    "point_x": "point0", "point_y": "point1",
    "ref_x": "ref_point0", "ref_y": "ref_point1",
    "speed_lin": "x0", "speed_ang": "x1",
    "x_ref_lin": "x_ref0", "x_ref_ang": "x_ref1",
    "u_lin": "u0", "u_ang": "u1", "s_lin": "S0", "s_ang": "S1",
    "e_lin": "e0", "e_ang": "e1",
    "f_hat_lin": "f_hat0", "f_hat_ang": "f_hat1",
    "g_hat_lin": "g_hat0", "g_hat_ang": "g_hat1",
    "delta_hat_lin": "delta_hat0", "delta_hat_ang": "delta_hat1",
    "u_delta_lin": "u_delta0", "u_delta_ang": "u_delta1",
    "weight_norm_f": "weight_norm0", "weight_norm_g": "weight_norm1",
    "weight_norm_delta": "weight_norm2",
}


def records_from_csv(path):
    """Rows of a nasmc_sim --csv file; its `controller` column names the
    runs. position_error (on the true pose) is kept for Fig. 5."""
    with open(path, newline="") as f:
        for raw in csv.DictReader(f):
            row = {"channel": os.path.basename(path)}
            for key, value in raw.items():
                if key is None:
                    continue
                name = CSV_COLUMNS.get(key.strip(), key.strip())
                try:
                    row[name] = float(value)
                except (TypeError, ValueError):
                    row[name] = value
            if "t" in row:
                row["utime"] = int(round(row["t"] * 1e6))
            row.setdefault("sequence", 0)
            yield row


def live_records(url, channel_filter, telemetry_t, duration, stats):
    """Listens on an LCM udpm:// URL with a socket of its own (Debian has no
    LCM Python binding) and yields decoded rows until duration passes or
    Ctrl-C. Only single-datagram messages, which telemetry_t always is."""
    match = re.fullmatch(r"udpm://([0-9.]+):([0-9]+)(\?.*)?", url)
    if not match:
        sys.exit("nasmc-plot: --live needs a udpm://GROUP:PORT URL")
    group, port = match.group(1), int(match.group(2))
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    if hasattr(socket, "SO_REUSEPORT"):
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    sock.bind(("", port))
    membership = struct.pack("=4s4s", socket.inet_aton(group),
                             socket.inet_aton("0.0.0.0"))
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, membership)
    deadline = time.monotonic() + duration if duration > 0 else None
    try:
        while deadline is None or time.monotonic() < deadline:
            timeout = 0.2 if deadline is None else max(
                0.0, min(0.2, deadline - time.monotonic()))
            ready, _, _ = select.select([sock], [], [], timeout)
            if not ready:
                yield None  # lets the caller redraw while the robot is quiet
                continue
            packet = sock.recv(65536)
            if len(packet) < 9:
                continue
            magic = struct.unpack(">I", packet[:4])[0]
            if magic == UDPM_FRAGMENT_MAGIC:
                stats["skipped"] += 1
                continue
            if magic != UDPM_SHORT_MAGIC:
                continue
            end = packet.find(b"\0", 8)
            if end < 0:
                continue
            channel = packet[8:end].decode("utf-8", "replace")
            if channel_filter and not channel_filter.fullmatch(channel):
                continue
            try:
                message = telemetry_t.decode(packet[end + 1:])
            except (ValueError, struct.error):
                stats["skipped"] += 1
                continue
            row = flatten(message)
            row["channel"] = channel
            yield row
    except KeyboardInterrupt:
        return
    finally:
        sock.close()


def mode_names(telemetry_t):
    """mode code -> controller name, from the MODE_ constants of the type
    (nasmc_controller_type_name's names, test_interface_codes checks)."""
    if telemetry_t is None:
        return {}
    return {getattr(telemetry_t, name): name[len("MODE_"):].lower()
            for name in dir(telemetry_t) if name.startswith("MODE_")}
