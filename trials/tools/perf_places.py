#!/usr/bin/env python3
"""Where a run's CPU goes, from a call-graph profile of every process (docs/performance.md,
"Where a lockstep trial's CPU goes").

    perf record -F 499 --call-graph dwarf,16384 -o P.data -- build/bin/usar_trials --study S.yaml ...
    perf script -i P.data -F comm,tid,ip,sym,dso > P.txt
    trials/tools/perf_places.py P.txt

Each sample goes to the first place its stack names: Fast DDS's event thread (heartbeats,
acknacks, timers), discovery, a DDS write (serialisation, history, send), a reader's listener
(take + our handler), Fast DDS's receive thread without a listener frame, a thread woken from a
wait, else our own code. Within a place, user or kernel (futex/scheduler, UDP, page faults,
other) by the sample's leaf. Prints the places, per process, the top frames of our own code and
the message types named in the DDS samples' stacks."""
import collections
import re
import sys

PLACES = [
    ("DDS event thread", ("ResourceEvent::event_service", "TimedEvent")),
    ("DDS discovery/liveliness", ("PDP", "EDP", "WLP", "ParticipantProxy")),
    ("DDS write", ("DataWriterImpl::write", "DataWriterImpl::create_new_change", "DataWriter::write")),
    ("DDS listener (take + handler)", ("on_data_available", "DataReaderImpl::take", "DataReaderImpl::read")),
    ("DDS receive (no listener)", ("ReceiverResource::OnDataReceived", "perform_listen_operation",
                                   "SharedMemChannelResource", "UDPChannelResource")),
    ("woken from a wait", ("wait", "Wait", "condition_variable", "sem_wait", "futex")),
]
KERNEL = [
    ("futex/scheduler", ("finish_task_switch", "schedule", "try_to_wake_up", "futex")),
    ("UDP", ("sendto", "sendmsg", "recvmsg", "recvfrom", "udp_")),
    ("page faults", ("page_fault", "exc_page", "clear_page")),
]


def read(path):
    samples, cur = [], None
    for line in open(path, errors="replace"):
        if not line.strip():
            if cur:
                samples.append(cur)
            cur = None
        elif not line[0].isspace():
            cur = {"comm": line.split()[0], "frames": []}
        elif cur is not None:
            parts = line.strip().split(None, 1)
            if len(parts) == 2:
                m = re.match(r"(.*) \((.*)\)$", parts[1])
                cur["frames"].append((m.group(1), m.group(2)) if m else (parts[1], ""))
    if cur:
        samples.append(cur)
    return samples


def names(frames, subs):
    return any(s in f[0] for f in frames for s in subs)


def place(frames):
    for name, subs in PLACES:
        if names(frames, subs):
            return name
    return "our code / other"


def kind(frames):
    if not frames or "kernel" not in frames[0][1]:
        return "user"
    for name, subs in KERNEL:
        if names(frames[:25], subs):
            return "kernel: " + name
    return "kernel: other"


def main():
    samples = [s for s in read(sys.argv[1]) if s["frames"]]
    n = len(samples)
    pct = lambda k: f"{100.0 * k / n:5.1f}%"
    places, kinds, per = collections.Counter(), collections.Counter(), collections.defaultdict(collections.Counter)
    ours, types = collections.Counter(), collections.Counter()
    for s in samples:
        p, k = place(s["frames"]), kind(s["frames"])
        places[(p, k)] += 1
        kinds[k] += 1
        per[s["comm"]][p] += 1
        if p == "our code / other":
            f = next((f[0] for f in s["frames"] if "usar::" in f[0]), "leaf " + s["frames"][0][0])
            ours[(s["comm"], f[:100])] += 1
        elif p.startswith("DDS write") or p.startswith("DDS listener") or p.startswith("DDS receive"):
            t = next((m.group(1) for f in s["frames"] for m in [re.search(r"usar_msgs::msg::dds_::(\w+?)_", f[0])] if m),
                     "?")
            types[(p.split(" (")[0], s["comm"], t)] += 1
    print(f"samples: {n}")
    print("== user / kernel")
    for k, c in kinds.most_common():
        print(pct(c), k)
    print("== place | user or kernel")
    for (p, k), c in places.most_common(30):
        print(pct(c), p, "|", k)
    print("== per process")
    for comm in sorted(per, key=lambda x: -sum(per[x].values())):
        print(f"{comm:16} {pct(sum(per[comm].values()))}: " +
              "; ".join(f"{p} {100.0 * c / n:.1f}" for p, c in per[comm].most_common(6)))
    print("== our code: the first usar:: frame (or the leaf)")
    for (comm, f), c in ours.most_common(25):
        print(pct(c), f"{comm:16}", f)
    print("== DDS samples by the message type their stack names (? = none)")
    for (p, comm, t), c in types.most_common(30):
        print(pct(c), f"{p:14} {comm:16} {t}")


if __name__ == "__main__":
    main()
