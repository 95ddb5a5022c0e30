/* libtrack plugin: pantiltsink, a GstBaseSink that points a pan-tilt
 * camera head at one of the tracks in the buffers' "track" metadata, with
 * libtrack's pan-tilt law (lt_pantilt) and servo layer (lt_servo). */
#ifndef GST_PAN_TILT_SINK_H
#define GST_PAN_TILT_SINK_H

#include <gst/gst.h>
#include <gst/base/gstbasesink.h>

G_BEGIN_DECLS

#define GST_TYPE_PAN_TILT_SINK (gst_pan_tilt_sink_get_type ())
G_DECLARE_FINAL_TYPE (GstPanTiltSink, gst_pan_tilt_sink, GST, PAN_TILT_SINK,
    GstBaseSink)

GST_ELEMENT_REGISTER_DECLARE (pantiltsink);

G_END_DECLS

#endif /* GST_PAN_TILT_SINK_H */
