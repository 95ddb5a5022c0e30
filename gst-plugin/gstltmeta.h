/* libtrack plugin: glue shared by the elements.
 *
 * The region-of-interest metadata the elements attach and read, so that any
 * element or application can use them through GStreamer's standard
 * GstVideoRegionOfInterestMeta:
 *   - roi_type "vehicle" (vehicleextract): the bounding box of a detection,
 *     meta->id its index in the frame, one parameter structure
 *     "libtrack/vehicle" with cx, cy (G_TYPE_DOUBLE, centre of gravity in
 *     frame pixels) and area (G_TYPE_INT, pixels), plus confidence
 *     (G_TYPE_DOUBLE, 0..1) from vehicledetect;
 *   - roi_type "vehicle-low" (vehicledetect's low-confidence band): a box
 *     the detector scored below its own threshold, with the parameters of
 *     a "vehicle" one; not a vehicle for counting or drawing, but a
 *     tracker's second pass may use it to keep a target it already has
 *     (ByteTrack's low-score boxes);
 *   - roi_type "track" (templatetrack): the tracked vehicle's box,
 *     meta->id the track id, one parameter structure "libtrack/track"
 *     with id (G_TYPE_INT), x, y (G_TYPE_INT, the tracked centre), score
 *     (G_TYPE_DOUBLE, mean absolute difference per pixel of the last
 *     match, 0..255, lower is better) and confidence (G_TYPE_DOUBLE,
 *     lt_track.confidence, 0..1, higher is better).
 * Also the mapping of GStreamer's video formats to libtrack's.
 */
#ifndef GST_LT_META_H
#define GST_LT_META_H

#include <gst/gst.h>
#include <gst/video/video.h>
#include <libtrack/libtrack.h>

G_BEGIN_DECLS

#define GST_LT_ROI_VEHICLE "vehicle"
#define GST_LT_ROI_VEHICLE_LOW "vehicle-low"
#define GST_LT_ROI_TRACK "track"
#define GST_LT_VEHICLE_PARAMS "libtrack/vehicle"
#define GST_LT_TRACK_PARAMS "libtrack/track"

/* The packed RGB family that libtrack reads without conversion. */
#define GST_LT_RGB_FORMATS \
  "RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR"

/* Raw video caps of the given formats at the sizes libtrack takes (1 to
 * 65536 pixels a side), for pad templates. */
#define GST_LT_VIDEO_CAPS(formats) \
  "video/x-raw, format = (string) " formats ", " \
  "width = (int) [ 1, 65536 ], height = (int) [ 1, 65536 ], " \
  "framerate = " GST_VIDEO_FPS_RANGE

/* caps (and filter, if not NULL) narrowed to frames of min_width ..
 * max_width x min_height .. max_height, in caps' order of preference: the
 * transform_caps of an in-place element whose settings allow only those
 * sizes, so that others are refused at negotiation. */
GstCaps *gst_lt_caps_limit_size (GstCaps * caps, GstCaps * filter,
    gint min_width, gint max_width, gint min_height, gint max_height);

/* libtrack's format for a GStreamer one: GRAY8 and the packed RGB family.
 * FALSE for anything else. */
gboolean gst_lt_format_from_video (GstVideoFormat format, lt_format * out);

/* A view of plane 0 of a mapped frame, in the given libtrack format: the
 * frame's own memory and stride, no copy. */
void gst_lt_image_from_frame (lt_image * img, const GstVideoFrame * frame,
    lt_format format);

GstVideoRegionOfInterestMeta *gst_lt_add_vehicle_meta (GstBuffer * buffer,
    const lt_blob * blob, gint index);
/* The same from its parts, of roi_type GST_LT_ROI_VEHICLE or
 * GST_LT_ROI_VEHICLE_LOW; confidence >= 0 (vehicledetect's) is added to
 * the parameters as "confidence" (G_TYPE_DOUBLE), < 0 leaves it out. */
GstVideoRegionOfInterestMeta *gst_lt_add_vehicle_meta_full (GstBuffer *
    buffer, const gchar * roi_type, gint x, gint y, gint w, gint h,
    gdouble cx, gdouble cy, gint area, gint index, gdouble confidence);

/* A track's meta: its centre (x, y), its box in whole pixels, its score
 * and confidence. */
GstVideoRegionOfInterestMeta *gst_lt_add_track_meta (GstBuffer * buffer,
    gint id, gint x, gint y, gint left, gint top, gint width, gint height,
    gdouble score, gdouble confidence);

gboolean gst_lt_meta_is (const GstVideoRegionOfInterestMeta * meta,
    const gchar * roi_type);

/* The centre of gravity of a "vehicle" meta (the box's centre if it carries
 * no libtrack/vehicle parameters, or a centre outside the box) and its area
 * (the box's area if not given). */
void gst_lt_vehicle_meta_get (GstVideoRegionOfInterestMeta * meta,
    gdouble * cx, gdouble * cy, gint * area);

/* The id, centre and score of a "track" meta; FALSE if it has no
 * libtrack/track parameters. */
gboolean gst_lt_track_meta_get (GstVideoRegionOfInterestMeta * meta,
    gint * id, gint * x, gint * y, gdouble * score);

/* The "vehicle" metas of buffer as tracker detections, in dets (an
 * lt_tracker_detection GArray, emptied first), and the "vehicle-low" ones
 * in low (the same; NULL: they are skipped): those whose centre lies in
 * roi (all when roi is NULL) and that lt_tracker_detection_check() takes
 * in a width x height frame (others are logged on element and skipped),
 * with the "confidence" double of their libtrack/vehicle parameters when
 * given (vehicleextract's have none: 1).  FALSE if there are none of
 * either kind. */
gboolean gst_lt_vehicle_detections (GstBuffer * buffer, const lt_roi * roi,
    gint width, gint height, GArray * dets, GArray * low,
    GstElement * element);

/* Frame-level traffic measures, a GstCustomMeta named "LtTrafficMeta"
 * (templatetrack attaches one per buffer; trackpublish reads it).  Its
 * structure, also named "LtTrafficMeta", holds in-view (G_TYPE_INT, tracks
 * in this frame), total (G_TYPE_INT64, distinct tracks so far) and flow
 * (G_TYPE_DOUBLE, tracks ended per minute over the last 60 s), and may hold
 * lines (GST_TYPE_ARRAY of GstStructure "line" with pos and neg,
 * G_TYPE_INT64, a count line's cumulative crossings each way).  A track
 * meta's parameters may also hold speed-kmh (G_TYPE_DOUBLE, km/h). */
#define GST_LT_TRAFFIC_META "LtTrafficMeta"
#define GST_LT_TRACK_SPEED "speed-kmh"

/* Registers the meta (once; any thread). */
void gst_lt_traffic_meta_register (void);

/* Attaches the meta with those fields, and lines if not NULL (taken, and
 * unset); its structure (owned by the meta) for more. */
GstStructure *gst_lt_add_traffic_meta (GstBuffer * buffer, gint in_view,
    gint64 total, gdouble flow, GValue * lines);

/* The meta's structure on buffer (owned by the meta), or NULL. */
const GstStructure *gst_lt_get_traffic_meta (GstBuffer * buffer);

G_END_DECLS

#endif /* GST_LT_META_H */
