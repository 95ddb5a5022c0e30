/* libtrack plugin: the roi property shared by vehicleextract,
 * vehicledetect and templatetrack (libtrack's lt-roi.h polygons). */
#ifndef GST_LT_ROI_H
#define GST_LT_ROI_H

#include <gst/gst.h>
#include <libtrack/lt-roi.h>

G_BEGIN_DECLS

/* The property's blurb, the same on every element. */
#define GST_LT_ROI_BLURB \
  "Regions of interest, polygons in frame pixels, \"x,y x,y x,y;x,y ...\" " \
  "(';' between polygons): only vehicles whose centre lies inside one " \
  "are kept (empty: the whole frame)"

/* Replaces roi's polygons with those of text, posting a
 * GST_ELEMENT_WARNING on element's bus for each malformed one (which is
 * skipped).  Returns how many polygons were kept. */
gint gst_lt_roi_parse (GstElement * element, lt_roi * roi, const gchar * text);

G_END_DECLS

#endif
