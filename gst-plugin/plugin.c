/* libtrack plugin: registers every element.  Each element's file defines
 * its registration (GST_ELEMENT_REGISTER_DEFINE_WITH_CODE, with its debug
 * category); adding an element is one line in LIBTRACK_ELEMENTS. */
#include <gst/gst.h>

#define LIBTRACK_ELEMENTS(E) \
  E (vehicleextract) \
  E (templatetrack) \
  E (pantiltsink) \
  LIBTRACK_DNN_ELEMENTS (E) \
  LT_TRACKPUBLISH (E)

/* vehicledetect only where libtrack-dnn (OpenCV's dnn module) is built. */
#ifdef LT_HAVE_DNN
#define LIBTRACK_DNN_ELEMENTS(E) E (vehicledetect)
#else
#define LIBTRACK_DNN_ELEMENTS(E)
#endif

/* trackpublish only where libmosquitto and json-glib were found. */
#ifdef LT_HAVE_TRACKPUBLISH
#define LT_TRACKPUBLISH(E) E (trackpublish)
#else
#define LT_TRACKPUBLISH(E)
#endif

#define DECLARE_ELEMENT(name) GST_ELEMENT_REGISTER_DECLARE (name);
#define REGISTER_ELEMENT(name) ret |= GST_ELEMENT_REGISTER (name, plugin);

LIBTRACK_ELEMENTS (DECLARE_ELEMENT)

static gboolean
plugin_init (GstPlugin * plugin)
{
  gboolean ret = FALSE;

  LIBTRACK_ELEMENTS (REGISTER_ELEMENT)
  return ret;
}

/* GST_PLUGIN_DEFINE leaves the descriptor's padding to the compiler. */
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
GST_PLUGIN_DEFINE (GST_VERSION_MAJOR, GST_VERSION_MINOR, libtrack,
    "Vision tracking for small unmanned aircraft: vehicle extraction, "
    "template tracking and traffic measures (libtrack)",
    plugin_init, VERSION, "LGPL", PACKAGE_NAME, PACKAGE_ORIGIN)
