/* libtrack plugin: vehicleextract, vehicle detection by colour saturation
 * (libtrack's lt_extract) as a GstVideoFilter working in place. */
#ifndef GST_VEHICLE_EXTRACT_H
#define GST_VEHICLE_EXTRACT_H

#include <gst/gst.h>
#include <gst/video/video.h>
#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

/* Which step of the extraction replaces the picture (the paper's figures
 * 9-12), or none. */
typedef enum {
  GST_VEHICLE_EXTRACT_SHOW_NONE = 0,
  GST_VEHICLE_EXTRACT_SHOW_SATURATION,
  GST_VEHICLE_EXTRACT_SHOW_MASK,
  GST_VEHICLE_EXTRACT_SHOW_CLOSED,
  GST_VEHICLE_EXTRACT_SHOW_COMPONENTS
} GstVehicleExtractShow;

/* How the size bounds left at 0 are chosen: by libtrack's vehicle rule
 * (lt_extract_vehicle_bounds: vehicle sizes, in metres when the ground size
 * of a pixel is known) or the paper's W/10 x H/10 .. W/3 x H/3. */
typedef enum {
  GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE = 0,
  GST_VEHICLE_EXTRACT_SIZE_RULE_PAPER
} GstVehicleExtractSizeRule;

#define GST_TYPE_VEHICLE_EXTRACT_SIZE_RULE \
  (gst_vehicle_extract_size_rule_get_type ())
GType gst_vehicle_extract_size_rule_get_type (void);

#define GST_TYPE_VEHICLE_EXTRACT_SHOW (gst_vehicle_extract_show_get_type ())
GType gst_vehicle_extract_show_get_type (void);

#define GST_TYPE_VEHICLE_EXTRACT (gst_vehicle_extract_get_type ())
G_DECLARE_FINAL_TYPE (GstVehicleExtract, gst_vehicle_extract, GST,
    VEHICLE_EXTRACT, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE (vehicleextract);

G_END_DECLS

#endif /* GST_VEHICLE_EXTRACT_H */
