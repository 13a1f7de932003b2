#include "idra/status.h"

const char *idra_strerror(int status) {
  switch (status) {
  case IDRA_OK: return "ok";
  case IDRA_EINVAL: return "invalid argument";
  case IDRA_ENOMEM: return "arena or buffer too small";
  case IDRA_ENOCONV: return "did not converge";
  case IDRA_ECORRUPT: return "corrupt data";
  case IDRA_ERANGE: return "value out of range";
  case IDRA_ESTATE: return "wrong state for this call";
  case IDRA_EMISMATCH: return "shape or scalar kind mismatch";
  default: return "unknown status";
  }
}
