"""What scripts/performance.sh's writers share: the machine's CPU name and load, and the replacement of a
generated section (between `<!-- NAME:start -->` and `<!-- NAME:end -->`) in a document."""


def cpu():
    """The CPU's model name from /proc/cpuinfo."""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def load_average():
    """The 1, 5 and 15 minute load averages, as /proc/loadavg gives them."""
    return open("/proc/loadavg").read().split()[:3]


def write_section(doc, name, section, before=None):
    """Put `section` (which starts and ends with the markers) in place of the old one; a new
    one goes before the heading `before` if given and present, else at the end. Prints it."""
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    text = open(doc).read()
    if start in text:
        a = text.index(start)
        b = text.index(end) + len(end + "\n")
        text = text[:a] + section + text[b:]
    elif before and before in text:
        at = text.index(before)
        text = text[:at] + section + "\n" + text[at:]
    else:
        text = text.rstrip() + "\n\n" + section
    open(doc, "w").write(text)
    print(section)
