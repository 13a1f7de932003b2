/* Saving state so that a crash at any moment leaves a loadable file: the
 * bytes go to a temporary file in the same folder and are fsync'ed; the
 * current file is hard-linked under a second temporary name that is renamed
 * over PATH.prev (so PATH and, after the first save, a complete PATH.prev
 * exist at every instant); the first temporary is renamed over PATH and the
 * folder is fsync'ed. A crash can leave PATH.tmpXXXXXX files behind:
 * atomic_file_clean removes them. */
#ifndef IDRA_TOOLS_ATOMIC_FILE_H
#define IDRA_TOOLS_ATOMIC_FILE_H

#include <stddef.h>

/* Writes data to path atomically. Returns 0, or -1 with errno set and a
 * reason in why (if not NULL, at least 256 bytes); path is then unchanged. */
int atomic_file_write(const char *path, const void *data, size_t size, char *why);

/* Removes the PATH.tmpXXXXXX files an interrupted save left beside path.
 * Returns how many, or -1 with a reason when the folder cannot be read. */
int atomic_file_clean(const char *path, char *why);

/* Test-only crash points: when set, called with "written", "synced",
 * "linked", "kept" and "renamed" as a save passes each step. */
extern void (*atomic_file_test_hook)(const char *step);

/* Reads the whole file into a malloc'ed buffer (*data, *size; free() it).
 * Refuses files larger than max_size. Returns 0, or -1 with a reason. */
int atomic_file_read(const char *path, size_t max_size, void **data, size_t *size, char *why);

#endif
