/* Saving state so that a crash at any moment leaves a loadable file: the
 * bytes go to a temporary file in the same folder, are fsync'ed, the previous
 * file is kept as PATH.prev (hard link, so PATH itself never disappears), the
 * temporary is renamed over PATH and the folder is fsync'ed. */
#ifndef IDRA_TOOLS_ATOMIC_FILE_H
#define IDRA_TOOLS_ATOMIC_FILE_H

#include <stddef.h>

/* Writes data to path atomically. Returns 0, or -1 with errno set and a
 * reason in why (if not NULL, at least 256 bytes); path is then unchanged. */
int atomic_file_write(const char *path, const void *data, size_t size, char *why);

/* Reads the whole file into a malloc'ed buffer (*data, *size; free() it).
 * Refuses files larger than max_size. Returns 0, or -1 with a reason. */
int atomic_file_read(const char *path, size_t max_size, void **data, size_t *size, char *why);

#endif
