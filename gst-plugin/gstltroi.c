/* libtrack plugin: the roi property's parsing with warnings (gstltroi.h). */
#include "gstltroi.h"

static void
warn_entry (const char *entry, size_t entry_len, const char *why, void *user)
{
  GstElement *element = user;
  gchar *text = g_strndup (entry, entry_len);

  GST_ELEMENT_WARNING (element, LIBRARY, SETTINGS,
      ("Skipping the region of interest \"%s\": %s.", text, why), (NULL));
  g_free (text);
}

gint
gst_lt_roi_parse (GstElement * element, lt_roi * roi, const gchar * text)
{
  return lt_roi_parse (roi, text, warn_entry, element);
}
