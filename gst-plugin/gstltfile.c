/* libtrack plugin: checked output files (see gstltfile.h). */
#include <errno.h>
#include <stdarg.h>

#include "gstltfile.h"

/* The errno of a failed stdio call; EIO if the C library left none. */
static void
keep_error (GstLtFile * file, gint err)
{
  if (!file->error)
    file->error = err ? err : EIO;
}

gboolean
gst_lt_file_open (GstLtFile * file, GstElement * element, const gchar * path)
{
  gst_lt_file_clear (file);
  file->f = fopen (path, "w");
  if (!file->f) {
    GST_ELEMENT_ERROR (element, RESOURCE, OPEN_WRITE,
        ("Could not open file \"%s\" for writing.", path), GST_ERROR_SYSTEM);
    return FALSE;
  }
  file->path = g_strdup (path);
  return TRUE;
}

void
gst_lt_file_printf (GstLtFile * file, const gchar * format, ...)
{
  va_list ap;
  gint ret;

  if (!file->f || file->error)
    return;
  va_start (ap, format);
  errno = 0;
  ret = vfprintf (file->f, format, ap);
  va_end (ap);
  if (ret < 0)
    keep_error (file, errno);
}

void
gst_lt_file_flush (GstLtFile * file)
{
  if (!file->f || file->error)
    return;
  errno = 0;
  if (fflush (file->f) != 0)
    keep_error (file, errno);
}

gboolean
gst_lt_file_check (GstLtFile * file, GstElement * element)
{
  if (!file->error)
    return TRUE;
  if (file->reported)
    return FALSE;
  file->reported = TRUE;
  /* The text is built here, before GST_ELEMENT_ERROR's own calls. */
  if (file->error == ENOSPC || file->error == EDQUOT)
    GST_ELEMENT_ERROR (element, RESOURCE, NO_SPACE_LEFT,
        ("Could not write to file \"%s\": %s.", file->path,
            g_strerror (file->error)), (NULL));
  else
    GST_ELEMENT_ERROR (element, RESOURCE, WRITE,
        ("Could not write to file \"%s\": %s.", file->path,
            g_strerror (file->error)), (NULL));
  return FALSE;
}

gboolean
gst_lt_file_close (GstLtFile * file, GstElement * element)
{
  if (file->f) {
    gst_lt_file_flush (file);
    errno = 0;
    if (fclose (file->f) != 0)
      keep_error (file, errno);
    file->f = NULL;
  }
  return gst_lt_file_check (file, element);
}

void
gst_lt_file_clear (GstLtFile * file)
{
  if (file->f)
    fclose (file->f);
  file->f = NULL;
  g_clear_pointer (&file->path, g_free);
  file->error = 0;
  file->reported = FALSE;
}
