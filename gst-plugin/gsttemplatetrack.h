/* libtrack plugin: templatetrack, multi-target SAD template tracking
 * (libtrack's lt_tracker) and traffic measures (lt_traffic) as a
 * GstVideoFilter working in place. */
#ifndef GST_TEMPLATE_TRACK_H
#define GST_TEMPLATE_TRACK_H

#include <gst/gst.h>
#include <gst/video/video.h>
#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

/* Where targets come from. */
typedef enum {
  GST_TEMPLATE_TRACK_MODE_MANUAL = 0,   /* a person or an application */
  GST_TEMPLATE_TRACK_MODE_AUTO,         /* upstream "vehicle" metadata */
  GST_TEMPLATE_TRACK_MODE_BOTH
} GstTemplateTrackMode;

#define GST_TYPE_TEMPLATE_TRACK_MODE (gst_template_track_mode_get_type ())
GType gst_template_track_mode_get_type (void);

/* How a target is searched for: libtrack's lt_search_mode. */
typedef enum {
  GST_TEMPLATE_TRACK_SEARCH_FULL = 0,   /* the whole window (the paper) */
  GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE  /* a small window first */
} GstTemplateTrackSearch;

#define GST_TYPE_TEMPLATE_TRACK_SEARCH (gst_template_track_search_get_type ())
GType gst_template_track_search_get_type (void);

#define GST_TYPE_TEMPLATE_TRACK (gst_template_track_get_type ())
G_DECLARE_FINAL_TYPE (GstTemplateTrack, gst_template_track, GST,
    TEMPLATE_TRACK, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE (templatetrack);

G_END_DECLS

#endif /* GST_TEMPLATE_TRACK_H */
