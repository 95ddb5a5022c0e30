#!/usr/bin/python3
"""track-app.py: embedding libtrack's GStreamer elements from Python.

It builds a pipeline around templatetrack, adds a target with the
"add-target" action signal before the first frame, and prints what the
element reports on the bus for every frame (its "templatetrack" element
messages, post-messages=true): the same lines as examples/track-app.c.

The default input is videotestsrc's moving ball, saturated red on grey,
whose first frame has the ball at the centre, where the target goes;
--input plays a video file instead (e.g. scripts/main.sh's clip).

Usage: examples/track-app.py [--frames N] [--input FILE] [--target X,Y]
It needs Debian's python3-gst-1.0 (GStreamer through gi), which
/usr/bin/python3 has, and finds the plugin as gst-launch-1.0 does:
GST_PLUGIN_PATH=build/gst-plugin examples/track-app.py
"""
import argparse
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402  (after require_version)


def print_frame(s):
    """One line per frame: its number and time, the counts, each track."""
    line = "frame %d" % s.get_value("frame")
    pts = s.get_value("pts")
    if pts != Gst.CLOCK_TIME_NONE:
        line += " at %.3f s" % (pts / Gst.SECOND)
    line += ": %d in view, %d in total" % (s.get_value("in-view"),
                                            s.get_value("total"))
    for t in s.get_value("tracks"):
        line += "; track %d at (%d, %d) score %.2f" % (
            t.get_value("id"), t.get_value("x"), t.get_value("y"),
            t.get_value("score"))
    print(line, flush=True)


def pipeline_description(args):
    if args.input:
        uri = Gst.filename_to_uri(args.input)
        return ('uridecodebin uri="%s" ! videoconvert ! '
                "templatetrack name=track post-messages=true ! fakesink" % uri)
    # A 48 pixel template holds all of the ball, so the track follows its
    # centre rather than sliding inside the uniform disc.
    return ("videotestsrc pattern=ball foreground-color=0xffff2020 "
            "background-color=0xff808080 num-buffers=%d ! "
            "video/x-raw,format=RGB,width=640,height=480,framerate=30/1 ! "
            "templatetrack name=track post-messages=true template-size=48 "
            "search-size=96 ! fakesink" % args.frames)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60,
                        help="frames of the ball (default 60)")
    parser.add_argument("--input", help="a video file instead of the ball")
    parser.add_argument("--target", default="320,240",
                        help="where the target goes, X,Y pixels")
    args = parser.parse_args()
    try:
        x, y = (int(v) for v in args.target.split(","))
    except ValueError:
        parser.error("--target is X,Y")
    if args.frames < 1:
        parser.error("--frames must be at least 1")

    Gst.init(None)
    try:
        pipeline = Gst.parse_launch(pipeline_description(args))
    except GLib.Error as e:
        print("track-app.py: %s (is GST_PLUGIN_PATH set to the built "
              "plugin?)" % e.message, file=sys.stderr)
        return 1
    track = pipeline.get_by_name("track")

    # Before the first frame: the target goes on frame 1, at (x, y).
    track_id = track.emit("add-target", x, y)
    print("add-target (%d, %d): track %d" % (x, y, track_id), flush=True)
    if track_id < 0:
        return 1

    bus = pipeline.get_bus()
    # A pipeline that cannot start has said why on the bus, or nothing:
    # then no message is waited for.
    wait = Gst.CLOCK_TIME_NONE
    if pipeline.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
        wait = 0
    status = 1
    try:
        while True:
            msg = bus.timed_pop_filtered(
                wait, Gst.MessageType.ELEMENT | Gst.MessageType.ERROR
                | Gst.MessageType.EOS)
            if msg is None:
                print("track-app.py: the pipeline did not start",
                      file=sys.stderr)
                break
            if msg.type == Gst.MessageType.ELEMENT:
                s = msg.get_structure()
                if msg.src == track and s.has_name("templatetrack"):
                    print_frame(s)
            elif msg.type == Gst.MessageType.ERROR:
                err, dbg = msg.parse_error()
                print("track-app.py: error from %s: %s\n%s" % (
                    msg.src.get_name(), err.message, dbg or ""),
                    file=sys.stderr)
                break
            elif msg.type == Gst.MessageType.EOS:
                status = 0
                break
    finally:
        # Elements are stopped before they go, whatever happened.
        pipeline.set_state(Gst.State.NULL)
    return status


if __name__ == "__main__":
    sys.exit(main())
