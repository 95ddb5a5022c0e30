/* libtrack plugin: vehicledetect, vehicle detection by a convolutional
 * detector (an ONNX model run through OpenCV's DNN module by libtrack-dnn,
 * its output decoded by libtrack's lt-detect) as a GstVideoFilter working
 * in place. */
#ifndef GST_VEHICLE_DETECT_H
#define GST_VEHICLE_DETECT_H

#include <gst/gst.h>
#include <gst/video/video.h>
#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

/* Whether large frames are cut into tiles. */
typedef enum {
  GST_VEHICLE_DETECT_TILE_AUTO = 0,  /* when the frame exceeds one input at scale */
  GST_VEHICLE_DETECT_TILE_OFF        /* the whole frame in one input */
} GstVehicleDetectTile;

#define GST_TYPE_VEHICLE_DETECT_TILE (gst_vehicle_detect_tile_get_type ())
GType gst_vehicle_detect_tile_get_type (void);

#define GST_TYPE_VEHICLE_DETECT (gst_vehicle_detect_get_type ())
G_DECLARE_FINAL_TYPE (GstVehicleDetect, gst_vehicle_detect, GST,
    VEHICLE_DETECT, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE (vehicledetect);

G_END_DECLS

#endif /* GST_VEHICLE_DETECT_H */
