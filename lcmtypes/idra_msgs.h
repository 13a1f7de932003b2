/* Checked decoding of the idra LCM messages (the .lcm files of lcmtypes/).
 *
 * The lcm-gen decoders trust every length field: a negative array or string
 * length crashes them, a huge one makes them try a multi-gigabyte malloc and
 * a failed decode leaks (../shared/NOTES.md). Everything that receives idra
 * messages therefore subscribes with the raw lcm_subscribe() and passes each
 * buffer through idra_msg_decode_<type>(): it checks the buffer first (size,
 * fingerprint, every length field against the bytes that remain and against
 * the limits, strings NUL-terminated with no interior NUL, no trailing
 * bytes) and only then calls the generated decoder, so a decoded message
 * re-encodes to exactly the bytes received. Rejected buffers are counted in
 * an idra_msg_counters by reason and never allocate.
 *
 * Semantic checks (joint names known, values finite) stay with the receiver. */
#ifndef IDRA_MSGS_H
#define IDRA_MSGS_H

#include <stddef.h>
#include <stdint.h>

#include "lcmtypes/idra_image_t.h"
#include "lcmtypes/idra_joint_command_t.h"
#include "lcmtypes/idra_joint_state_t.h"
#include "lcmtypes/idra_module_link_t.h"
#include "lcmtypes/idra_node_links_t.h"
#include "lcmtypes/idra_node_step_t.h"
#include "lcmtypes/idra_motor_command_t.h"
#include "lcmtypes/idra_scene_command_t.h"
#include "lcmtypes/idra_sim_truth_t.h"
#include "lcmtypes/idra_status_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Why a buffer was refused (0 = accepted). */
typedef enum idra_msg_error {
  IDRA_MSG_OK = 0,
  IDRA_MSG_ETRUNCATED = -1,   /* fewer bytes than the fields need */
  IDRA_MSG_ETRAILING = -2,    /* bytes left after the last field */
  IDRA_MSG_EFINGERPRINT = -3, /* not this message type (or another version of it) */
  IDRA_MSG_ELENGTH = -4,      /* a length field negative or above its limit */
  IDRA_MSG_ESTRING = -5,      /* a string not NUL-terminated, with an interior NUL, or too long */
  IDRA_MSG_EVALUE = -6,       /* fields that contradict each other (image size, formats) */
  IDRA_MSG_EDECODE = -7,      /* the generated decoder failed anyway (out of memory) */
} idra_msg_error;
#define IDRA_MSG_ERROR_KINDS 8

/* Upper bounds a receiver accepts. */
typedef struct idra_msg_limits {
  int32_t max_joints;      /* joint arrays (default 32) */
  int32_t max_samples;     /* motor profile samples (default 1024) */
  int32_t max_string;      /* characters of a string, NUL excluded (default 64) */
  int32_t max_width;       /* image width in pixels (default 4096) */
  int32_t max_height;      /* image height in pixels (default 4096) */
  int32_t max_image_bytes; /* image data bytes (default 16 MiB) */
  int32_t max_modules;     /* status modules and peers (default 64) */
  int32_t max_categories;  /* status activations per module (default 4096) */
  int32_t max_links;       /* links of a node_links_t (default 1088: 16 steps of 64 modules and a signal) */
} idra_msg_limits;

/* Accepted and dropped counts of one receiver. */
typedef struct idra_msg_counters {
  uint64_t accepted;                        /* decoded and handed on */
  uint64_t dropped;                         /* refused, all reasons */
  uint64_t by_reason[IDRA_MSG_ERROR_KINDS]; /* indexed by -idra_msg_error */
} idra_msg_counters;

/* The defaults above. */
idra_msg_limits idra_msg_default_limits(void);

/* Short English name of an idra_msg_error. */
const char *idra_msg_error_name(int error);

/* Adds one outcome (IDRA_MSG_OK or an error) to the counters. */
void idra_msg_count(idra_msg_counters *counters, int error);

/* Check only: IDRA_MSG_OK if the buffer is a well-formed message of the
 * type within the limits (NULL limits = defaults), else the reason. */
int idra_msg_check_image(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_joint_state(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_motor_command(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_joint_command(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_scene_command(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_sim_truth(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_status(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_module_link(const void *buf, size_t len, const idra_msg_limits *limits);
int idra_msg_check_node_step(const void *buf, size_t len, const idra_msg_limits *limits);
/* node_links_t: at most max_modules + 1 links (a node's modules and the
 * phylogenetic signal), each checked as a module_link_t */
int idra_msg_check_node_links(const void *buf, size_t len, const idra_msg_limits *limits);

/* Check, then decode into *out. On IDRA_MSG_OK the caller owns *out and
 * frees it with idra_<type>_decode_cleanup(); on an error *out holds nothing
 * to free. */
int idra_msg_decode_image(const void *buf, size_t len, const idra_msg_limits *limits, idra_image_t *out);
int idra_msg_decode_joint_state(const void *buf, size_t len, const idra_msg_limits *limits, idra_joint_state_t *out);
int idra_msg_decode_motor_command(const void *buf, size_t len, const idra_msg_limits *limits,
                                  idra_motor_command_t *out);
int idra_msg_decode_joint_command(const void *buf, size_t len, const idra_msg_limits *limits,
                                  idra_joint_command_t *out);
int idra_msg_decode_scene_command(const void *buf, size_t len, const idra_msg_limits *limits,
                                  idra_scene_command_t *out);
int idra_msg_decode_sim_truth(const void *buf, size_t len, const idra_msg_limits *limits, idra_sim_truth_t *out);
int idra_msg_decode_status(const void *buf, size_t len, const idra_msg_limits *limits, idra_status_t *out);
int idra_msg_decode_module_link(const void *buf, size_t len, const idra_msg_limits *limits, idra_module_link_t *out);
int idra_msg_decode_node_step(const void *buf, size_t len, const idra_msg_limits *limits, idra_node_step_t *out);
int idra_msg_decode_node_links(const void *buf, size_t len, const idra_msg_limits *limits, idra_node_links_t *out);

/* The 8-byte fingerprint every encoded message of the type starts with
 * (big-endian), for fuzz harnesses and tests. */
int64_t idra_msg_fingerprint_image(void);
int64_t idra_msg_fingerprint_joint_state(void);
int64_t idra_msg_fingerprint_motor_command(void);
int64_t idra_msg_fingerprint_joint_command(void);
int64_t idra_msg_fingerprint_scene_command(void);
int64_t idra_msg_fingerprint_sim_truth(void);
int64_t idra_msg_fingerprint_status(void);
int64_t idra_msg_fingerprint_module_link(void);
int64_t idra_msg_fingerprint_node_step(void);
int64_t idra_msg_fingerprint_node_links(void);

#ifdef __cplusplus
}
#endif
#endif
