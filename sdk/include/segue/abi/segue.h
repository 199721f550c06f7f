/* Segue skill ABI: umbrella header. Plain C11 (and C++): the only contract between a host and a
 * skill plugin. Specification: docs/abi.md. */
#ifndef SEGUE_ABI_SEGUE_H
#define SEGUE_ABI_SEGUE_H

#include "channel.h"
#include "descriptor.h"
#include "entry.h"
#include "factory.h"
#include "host.h"
#include "macros.h"
#include "skill.h"
#include "status.h"
#include "version.h"

#endif /* SEGUE_ABI_SEGUE_H */
