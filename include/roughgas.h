/*
 * roughgas.h - the whole public interface of libroughgas in one include
 * (installed as PREFIX/include/roughgas.h, the parts in
 * PREFIX/include/roughgas/; `pkg-config --cflags --libs roughgas`).
 *
 *   sim.h         the event-driven engine (rgs_): create, step, state
 *   run.h         a run: warm-up, samples, averages (rgrun_)
 *   params.h      the registry of a run's parameters (rg_param_, rg_set)
 *   checkpoint.h  run checkpoint files (rgck_)
 *   observe.h     instantaneous observables from arrays (rgo_)
 *   analysis.h    the paper's estimators on arrays (rga_)
 *   cellobs.h     the cell-wise observer of a run (rgco_)
 *   xyzread.h, xyzwrite.h   extended XYZ configurations (rgx_, rgxw_)
 *   capi.h        a flat interface of plain types, for ctypes (rgapi_)
 *   status.h, version.h, vec.h, collide.h, stats.h, wire.h   what they use
 *
 * Errors are values (status.h): a function that can fail returns an
 * rg_status and writes a one-line message into the caller's buffer.
 */
#ifndef ROUGHGAS_H
#define ROUGHGAS_H

#include "roughgas/version.h"
#include "roughgas/status.h"
#include "roughgas/vec.h"
#include "roughgas/collide.h"
#include "roughgas/sim.h"
#include "roughgas/stats.h"
#include "roughgas/observe.h"
#include "roughgas/cellobs.h"
#include "roughgas/run.h"
#include "roughgas/params.h"
#include "roughgas/checkpoint.h"
#include "roughgas/analysis.h"
#include "roughgas/xyzread.h"
#include "roughgas/xyzwrite.h"
#include "roughgas/capi.h"

#endif
