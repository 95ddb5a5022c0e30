/* libtrack plugin: trackpublish, the tracks of each frame as one JSON
 * message to an MQTT broker (libmosquitto) or a JSON-lines file, as a
 * pass-through GstBaseTransform. */
#ifndef GST_TRACK_PUBLISH_H
#define GST_TRACK_PUBLISH_H

#include <gst/gst.h>
#include <gst/base/gstbasetransform.h>

G_BEGIN_DECLS

#define GST_TYPE_TRACK_PUBLISH (gst_track_publish_get_type ())
G_DECLARE_FINAL_TYPE (GstTrackPublish, gst_track_publish, GST,
    TRACK_PUBLISH, GstBaseTransform)

GST_ELEMENT_REGISTER_DECLARE (trackpublish);

G_END_DECLS

#endif /* GST_TRACK_PUBLISH_H */
