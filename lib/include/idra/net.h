/* The network of Intentional Modules (thesis §3.1, §4.2, Appendix A.2
 * createIMNet / computeIASignal).
 *
 * Description: a plain C struct a host fills from INI files and firmware can
 * write as a static const table. Each module description names its layer,
 * its vector inputs (filters or other modules' category vectors, concatenated
 * in the order listed: sensory integration, §3.1.1), its signal links (other
 * modules' relevant signals) and its Intentional Module parameters. Endpoints
 * are indices (a filter kind, or a module's position in the description):
 * a host resolves names once with idra_net_find_module; the step never
 * touches a string.
 *
 * Signals: the phylogenetic signal is broadcast to every module (§3.1: it
 * receives nothing back). A module with signal links takes as its
 * phylogenetic input max(phylogenetic, relevant of each linked module):
 * the thesis's control links (A.2 ControlDelegate) carry a module's relevant
 * signal to another, and max keeps "relevant = max(phylogenetic, o)" meaning
 * "anything upstream found this relevant".
 *
 * Feedback: a link marked feedback reads the source's value of the PREVIOUS
 * step (zeros / 0 before the first step); every other module link is a
 * forward link and reads the value computed earlier in this step. Forward
 * links must form no cycle and may not go from a higher layer to a lower one.
 * The evaluation order is computed once at init: topological over forward
 * links, ties by (layer, index). Network output ("IA state" and "IA signal",
 * A.2): the module of the highest layer (desc.output selects one when the
 * highest layer has several).
 *
 * Validation at init (idra_net_validate): every error is IDRA_EINVAL (or
 * IDRA_ERANGE for counts past the capacity macros) and the offending module
 * and link are reported through an idra_net_error.
 *
 * Training, layer by layer (DESIGN.md §2), in training storage: in each
 * idra_net_step a module whose forward module sources are all trained
 * collects its input vector (its layer-1 predecessors categorise and learn
 * meanwhile); when it holds train_samples it is READY, and idra_net_train
 * trains every READY module (the host calls it between steps: it is the
 * expensive part). A module fed only by filters collects from the first
 * step. idra_net_progress says which module is collecting or waiting to
 * train and how far it is.
 *
 * Part of a network (distribution, DESIGN.md §8): a node of a network spread
 * over processes holds the whole description but steps only the modules
 * placed on it (idra_net_set_local); every other module's outputs arrive
 * from its node and are written in with idra_net_link_set before a module
 * that reads them steps. idra_net_step is exactly, in evaluation order,
 * idra_net_step_module for every local module, then idra_net_step_end: a
 * single process and a set of nodes compute the same bits. A remote
 * module's training phase (from its link) decides, as a local module's
 * would, when its readers start collecting. */
#ifndef IDRA_NET_H
#define IDRA_NET_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/filters.h"
#include "idra/im.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_NET_MAX_MODULES
#define IDRA_NET_MAX_MODULES 16 /* Intentional Modules per network (idra/config.h sets it: -Dnet_max_modules) */
#endif
#ifndef IDRA_NET_MAX_INPUTS
#define IDRA_NET_MAX_INPUTS 8 /* vector inputs per module */
#endif
#ifndef IDRA_NET_MAX_SIGNALS
#define IDRA_NET_MAX_SIGNALS 8 /* signal links into one module */
#endif
#ifndef IDRA_NET_MAX_LAYERS
#define IDRA_NET_MAX_LAYERS 16 /* layers are numbered 1..IDRA_NET_MAX_LAYERS */
#endif

/* "No index" in descriptions and reports. */
#define IDRA_NET_NONE UINT32_MAX

/* Where a vector input comes from. */
typedef enum idra_net_source {
  IDRA_NET_FROM_FILTER = 0, /* index is an idra_filter_kind */
  IDRA_NET_FROM_MODULE = 1, /* index is a module's position in the description */
} idra_net_source;

/* One vector input of a module (a vector link, A.2 linkVecList). */
typedef struct idra_net_input {
  idra_net_source from; /* filter or module */
  uint32_t index;       /* filter kind or module index */
  uint32_t len;         /* values it carries: the filter's length, or the source module's output length */
  uint8_t feedback;     /* module sources: 1 = previous step's vector (filters: must be 0) */
} idra_net_input;

/* One signal link into a module (A.2 linkSigList): the source's relevant signal. */
typedef struct idra_net_signal {
  uint32_t module;  /* source module index */
  uint8_t feedback; /* 1 = previous step's value */
} idra_net_signal;

/* One module of the description. */
typedef struct idra_net_module_desc {
  const char *name;   /* unique, non-empty (checked at init, used by hosts and reports, never in the step); may be NULL */
  uint32_t layer;     /* 1..IDRA_NET_MAX_LAYERS */
  uint32_t n_inputs;  /* 1..IDRA_NET_MAX_INPUTS */
  idra_net_input inputs[IDRA_NET_MAX_INPUTS];    /* concatenated in this order; lens sum to params.input_dim */
  uint32_t n_signals; /* 0..IDRA_NET_MAX_SIGNALS */
  idra_net_signal signals[IDRA_NET_MAX_SIGNALS];
  idra_im_params params; /* the module's parameters */
} idra_net_module_desc;

/* A whole network. Not referenced after init (the net copies what it needs). */
typedef struct idra_net_desc {
  uint32_t n_modules;                   /* 1..IDRA_NET_MAX_MODULES */
  const idra_net_module_desc *modules;  /* [n_modules] */
  uint32_t filter_len[IDRA_FILTER_KIND_COUNT]; /* length each filter provides; 0 = not provided */
  uint32_t output;                      /* output module, or IDRA_NET_NONE: the highest layer's single module */
} idra_net_desc;

/* What validation found. */
typedef enum idra_net_error_kind {
  IDRA_NET_ERR_NONE = 0,
  IDRA_NET_ERR_MODULE_COUNT,    /* n_modules 0 or > IDRA_NET_MAX_MODULES, modules NULL */
  IDRA_NET_ERR_LAYER,           /* layer 0 or > IDRA_NET_MAX_LAYERS */
  IDRA_NET_ERR_DUPLICATE_NAME,  /* module's name equals an earlier one's (or is empty) */
  IDRA_NET_ERR_INPUT_COUNT,     /* n_inputs 0 or > IDRA_NET_MAX_INPUTS, n_signals too large */
  IDRA_NET_ERR_UNKNOWN_FILTER,  /* filter kind unknown, not an idra_s vector, or not provided (filter_len 0) */
  IDRA_NET_ERR_UNKNOWN_MODULE,  /* module index >= n_modules (vector or signal link) */
  IDRA_NET_ERR_DIMENSION,       /* link len != the source's length, or lens do not sum to input_dim */
  IDRA_NET_ERR_FEEDBACK_FILTER, /* a filter input marked feedback */
  IDRA_NET_ERR_BACKWARD,        /* forward link from a higher layer to a lower one */
  IDRA_NET_ERR_CYCLE,           /* forward links form a cycle (reported on a link of it) */
  IDRA_NET_ERR_PARAMS,          /* the module's idra_im_params fail idra_im_params_check */
  IDRA_NET_ERR_OUTPUT,          /* output index unknown, or the highest layer has several modules */
} idra_net_error_kind;

/* Where validation failed. link: index into inputs[] (signal = 0) or
 * signals[] (signal = 1), IDRA_NET_NONE when the module itself is wrong. */
typedef struct idra_net_error {
  idra_net_error_kind kind;
  uint32_t module; /* offending module index, or IDRA_NET_NONE */
  uint32_t link;   /* offending link index, or IDRA_NET_NONE */
  uint8_t signal;  /* 1 if link indexes signals[] */
} idra_net_error;

/* Wiring of one module as the step uses it (copied from the description). */
typedef struct idra_net_node {
  uint32_t layer;
  uint32_t n_inputs;
  idra_net_input inputs[IDRA_NET_MAX_INPUTS];
  uint32_t n_signals;
  idra_net_signal signals[IDRA_NET_MAX_SIGNALS];
  uint8_t feeds_back; /* 1 if some feedback link reads this module (its previous outputs are kept) */
} idra_net_node;

/* A network. Caller-owned; storage from the arena given to init. Read-only for users. */
typedef struct idra_net {
  uint32_t n_modules;
  idra_im modules[IDRA_NET_MAX_MODULES];   /* in description order */
  idra_net_node nodes[IDRA_NET_MAX_MODULES];
  uint32_t order[IDRA_NET_MAX_MODULES];    /* evaluation order (module indices) */
  uint32_t output;                          /* output module index */
  idra_im_storage storage;
  uint32_t filter_len[IDRA_FILTER_KIND_COUNT];
  uint32_t filter_used;            /* bit k set when some module reads filter kind k */
  idra_s *input;                   /* scratch: the largest concatenated input */
  idra_s *prev_out[IDRA_NET_MAX_MODULES];  /* previous step's category vector (feedback sources), else NULL */
  idra_s prev_relevant[IDRA_NET_MAX_MODULES]; /* previous step's relevant signal of every module */
  idra_s phylogenetic;             /* last step's broadcast phylogenetic signal */
  uint64_t steps;                  /* idra_net_step calls since init */
  uint32_t filter_mask[IDRA_NET_MAX_MODULES]; /* bit k set when module i reads filter kind k */
  uint32_t local;                  /* bit i set when module i steps here (init: every module) */
  idra_im_phase link_phase[IDRA_NET_MAX_MODULES]; /* a remote module's phase, as its last link said */
} idra_net;

/* One module's telemetry after a step (pointers into the net, valid until the next step). */
typedef struct idra_net_telemetry {
  idra_s phylogenetic;        /* the module's phylogenetic input (after signal links) */
  idra_s ontogenetic;         /* o */
  idra_s relevant;            /* r */
  uint32_t categories;        /* categories existing */
  const idra_s *activations;  /* [n_activations] category vector */
  uint32_t n_activations;     /* the module's output length */
  idra_im_phase phase;        /* collecting / ready / trained */
  uint32_t collected;         /* samples collected */
  uint32_t required;          /* train_samples */
} idra_net_telemetry;

/* Where layer-by-layer training is. */
typedef struct idra_net_progress {
  uint32_t trained;    /* modules trained */
  uint32_t n_modules;  /* modules in the net */
  uint32_t module;     /* first untrained module in evaluation order, or IDRA_NET_NONE when all are trained */
  idra_im_phase phase; /* its phase (COLLECTING or READY) */
  uint32_t collecting; /* 1 if it is collecting now (its forward sources are trained and it has training storage) */
  uint32_t collected;  /* its samples so far */
  uint32_t required;   /* its train_samples */
  uint32_t ready;      /* modules READY for idra_net_train */
} idra_net_progress;

/* Index of the module called name in d (init-time helper for hosts; a
 * linear search with strcmp), or IDRA_NET_NONE. */
uint32_t idra_net_find_module(const idra_net_desc *d, const char *name);

/* Checks the description (see the file comment). err may be NULL; on
 * success it reports IDRA_NET_ERR_NONE. */
int idra_net_validate(const idra_net_desc *d, idra_net_error *err) IDRA_MUST_CHECK;

/* Arena bytes idra_net_init takes for d with the given storage (run: trained
 * models only; training: plus every module's sample storage). */
int idra_net_bytes(const idra_net_desc *d, idra_im_storage storage, size_t *bytes) IDRA_MUST_CHECK;

/* Workspace bytes idra_net_train needs: the largest module's training scratch. */
int idra_net_train_workspace_bytes(const idra_net_desc *d, size_t *bytes) IDRA_MUST_CHECK;

/* Validates d (errors as idra_net_validate, reported in err), then builds
 * every module in a. IDRA_ENOMEM for a short arena (arena left as it was). */
int idra_net_init(idra_net *net, const idra_net_desc *d, idra_im_storage storage, idra_arena *a,
                  idra_net_error *err) IDRA_MUST_CHECK;

/* One step: views[kind] is each filter's output of this frame (only the
 * filters the net reads must be present); phylogenetic is this step's
 * phylogenetic signal ([0, 1], idra_phylogenetic_step). Runs every module in
 * evaluation order; in training storage also collects samples (see the file
 * comment). IDRA_EINVAL if a needed view is missing, IDRA_EMISMATCH if its
 * length differs from the description; the step then changes nothing. */
int idra_net_step(idra_net *net, const idra_filter_view views[IDRA_FILTER_KIND_COUNT], idra_s phylogenetic)
    IDRA_MUST_CHECK;

/* Trains every READY module (scratch from ws, restored on return); *trained
 * (may be NULL) receives how many. IDRA_OK also when none was ready; the
 * first error of a module's training is returned (modules trained before it
 * stay trained; IDRA_ENOCONV counts as trained). */
int idra_net_train(idra_net *net, idra_arena *ws, uint32_t *trained) IDRA_MUST_CHECK;

/* The network output of the last step ("IA state" and "IA signal", A.2):
 * *state points at the output module's category vector (*len values),
 * *relevant its relevant signal. Any output pointer may be NULL. */
void idra_net_output(const idra_net *net, const idra_s **state, uint32_t *len, idra_s *relevant);

/* Telemetry of module i after the last step. IDRA_EINVAL for i out of range. */
int idra_net_telemetry_get(const idra_net *net, uint32_t i, idra_net_telemetry *t) IDRA_MUST_CHECK;

/* Training progress (see idra_net_progress). */
void idra_net_progress_get(const idra_net *net, idra_net_progress *p);

/* 1 when every module is trained. A remote module whose link said READY
 * counts as trained: its node trains it right after the step that filled
 * it, as idra_agent_step does in one process. */
int idra_net_trained(const idra_net *net);

/* Makes the modules of bit mask `local` the ones this net steps; the others
 * are remote (their outputs come from idra_net_link_set; their phase starts
 * as this net's own copy of them has it: COLLECTING in a new net, TRAINED
 * in one loaded from a state trained whole). IDRA_EINVAL for a bit past
 * n_modules. */
int idra_net_set_local(idra_net *net, uint32_t local) IDRA_MUST_CHECK;

/* Writes remote module i's outputs of this step, as its node computed them:
 * its category vector (len = its output length), relevant signal, its
 * ontogenetic part (what a returning gaze walks on) and phase. IDRA_EINVAL
 * for a local module, i out of range, NULL values or a phase out of range;
 * IDRA_EMISMATCH for another length. */
int idra_net_link_set(idra_net *net, uint32_t i, const idra_s *values, uint32_t len, idra_s relevant,
                      idra_s ontogenetic, idra_im_phase phase) IDRA_MUST_CHECK;

/* Steps local module i alone (collecting, in training storage, as
 * idra_net_step does): its sources' outputs of this step must be in (local
 * modules stepped before it, remote ones set by idra_net_link_set).
 * IDRA_EINVAL for a remote or unknown module or a missing view,
 * IDRA_EMISMATCH for a view of another length. */
int idra_net_step_module(idra_net *net, uint32_t i, const idra_filter_view views[IDRA_FILTER_KIND_COUNT],
                         idra_s phylogenetic) IDRA_MUST_CHECK;

/* Ends a step taken module by module: keeps every module's outputs (local
 * and remote) for the feedback links of the next step. */
void idra_net_step_end(idra_net *net);

/* Module i's phase as this net sees it: its own for a local module, its
 * link's for a remote one (IDRA_IM_COLLECTING for i out of range). */
idra_im_phase idra_net_module_phase(const idra_net *net, uint32_t i);

#ifdef __cplusplus
}
#endif
#endif
