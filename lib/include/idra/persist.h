/* Saved state (thesis §4.3 "Save Data"): the learned state of a network
 * (and, through the same chunk format, of anything built on it, such as the
 * Motor System's clusters and State-Action tables) serialised into a caller
 * buffer.
 *
 * Blob layout, every integer little-endian whatever the host:
 *   header (20 bytes)
 *     0  magic "IDRS"              4  format version (u16, IDRA_PERSIST_VERSION)
 *     6  scalar kind (u8: 0 fixed, 1 float)   7  reserved (0)
 *     8  total length (u32, header included)  12 chunk count (u32)
 *     16 CRC-32 (IEEE 802.3, idra/crc32.h) of bytes [0, 16) then [20, length)
 *   chunks, each
 *     type (u32, a fourcc, IDRA_PERSIST_FOURCC), index (u32, e.g. a module),
 *     payload length (u32), payload, zero padding to a multiple of 4.
 * A reader skips chunk types it does not know, so other modules add their
 * own chunks without a format break; a chunk's payload layout is versioned
 * by its type (a new layout takes a new type). The header's first 20 bytes
 * keep this layout in every format version, so a reader can always say
 * which version and scalar kind a blob is.
 * Payload values: u32/i32 as 4 bytes, u64/i64 as 8, idra_s as its raw 32-bit
 * pattern (fixed: the Q16.16 int32; float: the IEEE binary32 bits),
 * idra_acc and idra_kmeans_sum as 64 bits (fixed: int64; float: binary64
 * bits). A blob therefore only loads into the scalar build that wrote it
 * (IDRA_EMISMATCH otherwise).
 *
 * The network's chunks (idra_net_save / idra_net_load):
 *   IDRA_PERSIST_NET  index 0: module count, then per module its input_dim,
 *       ICA component capacity, category capacity and layer (the shape);
 *   IDRA_PERSIST_IM   index i: module i's learned state: a kind word, 0
 *       untrained, 1 trained, 2 untrained with collected samples. Trained:
 *       the ICA model (n_components, mean, IC rows, ic_shift, offset), the
 *       categories (count, counts, sums: centroids are recomputed) and the
 *       Hebbian weights (count, weights). Collecting: the sample count and
 *       the samples, so that a training cut short resumes where it stopped
 *       (a module in run storage drops them and starts collecting again).
 * Not saved: the last step's outputs and the previous-step values of
 * feedback links (they restart at zero).
 *
 * Provenance (idra_persist_put_origin / idra_persist_peek):
 *   IDRA_PERSIST_ORIGIN index 0, 28 bytes: the caller's configuration hash
 *       (u64), the writing library's IDRA_VERSION (u32, idra/config.h) and
 *       a build/tool tag (IDRA_PERSIST_TAG_BYTES bytes, NUL-padded).
 *   With the header's format version and scalar kind it says where a blob
 *   comes from, so a program can refuse another configuration's or build's
 *   state with the reason before loading anything. The library only records
 *   it: whether a hash or tag fits is the caller's judgement. An agent blob
 *   (idra_agent_save) always carries one; a network blob has none. It is a
 *   new chunk type within format version 1: readers that predate it skip it.
 *
 * Loading (idra_net_load) checks the header, the CRC, every length and
 * every value against the network it loads into (shape, capacities, ranges
 * the step relies on: counts >= 1, |IC mantissa| < 2^23, ic_shift range,
 * weights in [0, 1], finite floats) before it changes anything: on any error
 * the network is exactly as it was. Errors: IDRA_ECORRUPT (bad magic,
 * length, CRC, chunk or value), IDRA_EMISMATCH (other format version, scalar
 * kind or network shape). It never reads past the blob's length nor writes
 * past the network's storage.
 *
 * Fuzzing: compiled with -DIDRA_PERSIST_NO_CRC the reader skips the CRC
 * comparison (only ever in the fuzz build), so random inputs reach the
 * structural checks. */
#ifndef IDRA_PERSIST_H
#define IDRA_PERSIST_H

#include <stddef.h>
#include <stdint.h>

#include "idra/net.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IDRA_PERSIST_VERSION 1u

/* The first word of an IDRA_PERSIST_IM chunk: what the module holds. */
#define IDRA_PERSIST_IM_UNTRAINED 0u  /* nothing learned, nothing collected */
#define IDRA_PERSIST_IM_TRAINED 1u    /* ICA model, categories, weights */
#define IDRA_PERSIST_IM_COLLECTING 2u /* untrained, with its collected samples */
#define IDRA_PERSIST_HEADER_BYTES 20u
#define IDRA_PERSIST_CHUNK_HEADER_BYTES 12u
#define IDRA_PERSIST_FOURCC(a, b, c, d) \
  ((uint32_t)(uint8_t)(a) | (uint32_t)(uint8_t)(b) << 8 | (uint32_t)(uint8_t)(c) << 16 | (uint32_t)(uint8_t)(d) << 24)
#define IDRA_PERSIST_NET IDRA_PERSIST_FOURCC('N', 'E', 'T', '1') /* network shape */
#define IDRA_PERSIST_IM IDRA_PERSIST_FOURCC('I', 'M', 'S', '1')  /* one module's learned state */
#define IDRA_PERSIST_ORIGIN IDRA_PERSIST_FOURCC('O', 'R', 'G', '1') /* provenance */

/* Header scalar kinds; IDRA_PERSIST_SCALAR_KIND is this build's. */
#define IDRA_PERSIST_SCALAR_FIXED 0u
#define IDRA_PERSIST_SCALAR_FLOAT 1u
#define IDRA_PERSIST_SCALAR_KIND (IDRA_SCALAR_FIXED ? IDRA_PERSIST_SCALAR_FIXED : IDRA_PERSIST_SCALAR_FLOAT)

/* Bytes of the origin's tag. */
#define IDRA_PERSIST_TAG_BYTES 16u
/* Bytes of the origin chunk (header + payload). */
#define IDRA_PERSIST_ORIGIN_BYTES (IDRA_PERSIST_CHUNK_HEADER_BYTES + 12u + IDRA_PERSIST_TAG_BYTES)

/* What the caller records about a blob (the IDRA_PERSIST_ORIGIN chunk). */
typedef struct idra_persist_origin {
  uint64_t config_hash;             /* the caller's hash of the configuration the state belongs to */
  char tag[IDRA_PERSIST_TAG_BYTES]; /* build/tool tag, NUL-padded (not terminated when all 16 are used) */
} idra_persist_origin;

/* Why idra_persist_peek stopped (IDRA_PERSIST_FAULT_NONE: a good blob). */
typedef enum idra_persist_fault {
  IDRA_PERSIST_FAULT_NONE = 0,
  IDRA_PERSIST_FAULT_MAGIC,     /* not a blob: shorter than the magic, or another magic */
  IDRA_PERSIST_FAULT_TRUNCATED, /* shorter than the header, or than the length the header gives */
  IDRA_PERSIST_FAULT_HEADER,    /* malformed header (length below the header or not a multiple of 4, reserved byte) */
  IDRA_PERSIST_FAULT_CRC,       /* CRC-32 mismatch */
  IDRA_PERSIST_FAULT_VERSION,   /* another format version (IDRA_EMISMATCH) */
  IDRA_PERSIST_FAULT_CHUNKS,    /* chunk framing: count, lengths, padding */
  IDRA_PERSIST_FAULT_ORIGIN,    /* a malformed origin chunk */
  IDRA_PERSIST_FAULT_SCALAR,    /* written by the other scalar build (IDRA_EMISMATCH) */
} idra_persist_fault;

/* A blob's header and provenance as far as idra_persist_peek could read them. */
typedef struct idra_persist_info {
  idra_persist_fault fault; /* what stopped the peek */
  int has_header;           /* 1 once the header was read: the next four fields are valid */
  uint32_t version;         /* format version */
  uint32_t scalar_kind;     /* IDRA_PERSIST_SCALAR_FIXED or _FLOAT (or another value, then fault is SCALAR) */
  uint32_t len;             /* blob length in bytes, header included (the buffer may hold more) */
  uint32_t chunks;          /* chunk count */
  int has_origin;           /* 1 once an origin chunk was read: the next two fields are valid */
  uint32_t lib_version;     /* IDRA_VERSION of the library that wrote the blob */
  idra_persist_origin origin;
} idra_persist_info;

/* Builds a blob in a caller buffer. After an error every call is a no-op and
 * the first error is reported by idra_persist_writer_finish. */
typedef struct idra_persist_writer {
  uint8_t *buf;       /* caller's buffer (not owned) */
  size_t cap;         /* its size */
  size_t len;         /* bytes written so far */
  size_t chunk_start; /* offset of the open chunk's header, or SIZE_MAX */
  uint32_t chunks;    /* chunks finished */
  int err;            /* first error (IDRA_ENOMEM when the buffer is short, IDRA_ESTATE for misuse) */
} idra_persist_writer;

/* Starts a blob in buf[0..cap) (the header is written by finish). */
int idra_persist_writer_init(idra_persist_writer *w, void *buf, size_t cap) IDRA_MUST_CHECK;
/* Opens a chunk of this type and index (one chunk open at a time). */
void idra_persist_chunk_begin(idra_persist_writer *w, uint32_t type, uint32_t index);
/* Appends values to the open chunk. */
void idra_persist_put_u32(idra_persist_writer *w, uint32_t v);
void idra_persist_put_u64(idra_persist_writer *w, uint64_t v);
void idra_persist_put_s(idra_persist_writer *w, const idra_s *v, size_t n);     /* n idra_s */
void idra_persist_put_acc(idra_persist_writer *w, const idra_acc *v, size_t n); /* n idra_acc */
void idra_persist_put_bytes(idra_persist_writer *w, const void *v, size_t n);
/* Closes the open chunk (pads it to 4 bytes). */
void idra_persist_chunk_end(idra_persist_writer *w);
/* Appends the origin chunk: the caller's hash and tag, this library's
 * IDRA_VERSION. Call it with no chunk open (IDRA_ESTATE otherwise, at finish). */
void idra_persist_put_origin(idra_persist_writer *w, const idra_persist_origin *origin);
/* Writes the header and CRC; *len (may be NULL) receives the blob's length.
 * Returns the first error of the writer, IDRA_ESTATE if a chunk is open. */
int idra_persist_writer_finish(idra_persist_writer *w, size_t *len) IDRA_MUST_CHECK;

/* A checked blob. */
typedef struct idra_persist_reader {
  const uint8_t *buf; /* the blob (not owned) */
  size_t len;         /* its length, from the header (<= the buffer) */
  uint32_t chunks;    /* chunk count from the header */
} idra_persist_reader;

/* One chunk's payload, read with the idra_persist_get_* functions: a read
 * past the end sets err (IDRA_ECORRUPT) and returns zeros. */
typedef struct idra_persist_chunk {
  uint32_t type, index;
  const uint8_t *data; /* payload (inside the blob) */
  size_t len;          /* payload bytes */
  size_t pos;          /* read position */
  int err;             /* IDRA_OK or IDRA_ECORRUPT */
} idra_persist_chunk;

/* Reads a blob's header and origin chunk without loading anything: checks,
 * in this order, the magic, the header, the length within buf_len, the CRC,
 * the format version, the chunk framing, the origin chunk (when there is
 * one) and the scalar kind, and stops at the first fault. *info is filled
 * as far as the blob could be read (a scalar-kind mismatch still reports
 * the origin). IDRA_OK, IDRA_EMISMATCH (version, scalar kind) or
 * IDRA_ECORRUPT (any other fault); IDRA_EINVAL for NULL arguments. */
int idra_persist_peek(const void *buf, size_t buf_len, idra_persist_info *info) IDRA_MUST_CHECK;
/* A short English phrase for a fault ("CRC-32 mismatch"); static storage. */
const char *idra_persist_fault_name(idra_persist_fault fault);

/* Checks the blob as idra_persist_peek does. IDRA_ECORRUPT or
 * IDRA_EMISMATCH (version, scalar kind). */
int idra_persist_reader_init(idra_persist_reader *r, const void *buf, size_t buf_len) IDRA_MUST_CHECK;
/* Chunk number i (0..chunks-1) into *c. IDRA_ECORRUPT for i out of range. */
int idra_persist_chunk_at(const idra_persist_reader *r, uint32_t i, idra_persist_chunk *c) IDRA_MUST_CHECK;
/* The first chunk of this type and index. IDRA_ECORRUPT when there is none. */
int idra_persist_find(const idra_persist_reader *r, uint32_t type, uint32_t index, idra_persist_chunk *c)
    IDRA_MUST_CHECK;
uint32_t idra_persist_get_u32(idra_persist_chunk *c);
uint64_t idra_persist_get_u64(idra_persist_chunk *c);
/* Reads n idra_s / idra_acc into out (out may be NULL to skip them). */
void idra_persist_get_s(idra_persist_chunk *c, idra_s *out, size_t n);
void idra_persist_get_acc(idra_persist_chunk *c, idra_acc *out, size_t n);
/* Payload bytes not read yet. */
size_t idra_persist_remaining(const idra_persist_chunk *c);

/* Bytes idra_net_save appends for this network (chunks only, no header). */
size_t idra_net_save_bytes(const idra_net *net);
/* Appends the network's chunks (shape + every module) to an open writer. */
int idra_net_save(const idra_net *net, idra_persist_writer *w) IDRA_MUST_CHECK;
/* Loads the network's chunks from a checked blob into net, all or nothing
 * (see the file comment). Other chunk types are ignored. */
int idra_net_load(idra_net *net, const idra_persist_reader *r) IDRA_MUST_CHECK;

/* Whole blob of just the network: header + chunks into buf[0..cap). */
size_t idra_net_blob_bytes(const idra_net *net);
int idra_net_save_blob(const idra_net *net, void *buf, size_t cap, size_t *len) IDRA_MUST_CHECK;
/* idra_persist_reader_init + idra_net_load. */
int idra_net_load_blob(idra_net *net, const void *buf, size_t len) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif
