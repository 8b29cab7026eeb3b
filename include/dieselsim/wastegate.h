/**
 * @file wastegate.h
 * @brief A wastegate: an orifice from the exhaust manifold to the turbine
 * outlet that bypasses the turbine, opened by boost pressure or by the caller.
 *
 * Flow: the compressible orifice law of the valves with area
 * u A_max, u in [0, 1].  Actuator: u = clamp((p_sense − p_open)/p_span, 0, 1)
 * with p_sense the pressure of the sensed manifold (the intake manifold:
 * boost).  docs/physics/turbocharger.md.
 */
#ifndef DIESELSIM_WASTEGATE_H
#define DIESELSIM_WASTEGATE_H

#include "common.h"
#include "manifold.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A wastegate (opaque handle; reference-counted). */
typedef struct ds_wastegate ds_wastegate;

/**
 * Create a wastegate, closed (opening 0, no actuator) and unconnected.  The
 * context is referenced.
 * @param[out] out  receives the new wastegate; NULL on failure.
 * @param ctx       the context; receives the error message.
 * @param max_area  effective flow area when fully open [m^2] (0..0.05).
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID or ::DS_ERR_NOMEM.
 */
DS_API int ds_wastegate_new(ds_wastegate **out, ds_context *ctx, double max_area);
/** Drop the caller's reference; NULL is a no-op. */
DS_API void ds_wastegate_free(ds_wastegate *wg);

/** Ports. */
typedef enum ds_wastegate_port_id {
    DS_WG_INLET = 0, /**< exhaust manifold */
    DS_WG_OUTLET = 1 /**< turbine outlet */
} ds_wastegate_port_id;

/**
 * Connect a port to a manifold (referenced; replaces any previous
 * connection).  Both ports must be connected before ds_engine_start().
 * @param wg    the wastegate.
 * @param port  a ::ds_wastegate_port_id.
 * @param m     the manifold.
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID (@p port) or ::DS_ERR_STATE (part of a
 * started engine).
 */
DS_API int ds_wastegate_connect(ds_wastegate *wg, int port, ds_manifold *m);

/**
 * Pressure actuator: opening u = clamp((p - @p open_pressure)/@p span, 0, 1)
 * with p the pressure of @p sense; replaces a fixed opening.
 * @param wg             the wastegate.
 * @param sense          the manifold whose pressure is sensed, usually the
 *                       intake manifold (referenced).
 * @param open_pressure  pressure at which it starts to open [Pa] (1e4..1e7).
 * @param span           pressure rise from closed to fully open [Pa] (0 < span <= 1e7).
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID or ::DS_ERR_STATE (part of a started
 * engine).
 */
DS_API int ds_wastegate_set_actuator(ds_wastegate *wg, ds_manifold *sense, double open_pressure,
                                     double span);

/**
 * Fixed opening set by the caller; removes the actuator.
 * @param wg  the wastegate.
 * @param u   opening [-] (0 = closed, the default, .. 1 = fully open).
 * @return ::DS_OK, ::DS_ERR_NULL or ::DS_ERR_INVALID.
 */
DS_API int ds_wastegate_set_opening(ds_wastegate *wg, double u);

/** Instantaneous values. */
typedef enum ds_wastegate_value_id {
    DS_WV_OPENING = 0,    /**< u [-] */
    DS_WV_FLOW = 1,       /**< inlet to outlet [kg/s] */
    DS_WV_MASS = 2,       /**< mass bypassed since start [kg] */
    DS_WV_VALUE_COUNT = 3 /**< number of values in this version */
} ds_wastegate_value_id;

/**
 * Read an instantaneous value (at the engine's last accepted step; 0 before
 * a run).
 * @param wg        the wastegate.
 * @param id        a ::ds_wastegate_value_id.
 * @param[out] out  receives the value in the unit of @p id.
 * @return ::DS_OK, ::DS_ERR_NULL or ::DS_ERR_UNKNOWN_NAME (@p id).
 */
DS_API int ds_wastegate_value(const ds_wastegate *wg, int id, double *out);
/** Stable snake_case name of a wastegate value, e.g. "opening".  (Since 0.2.)
 * @param id  a ::ds_wastegate_value_id.
 * @return a static string; NULL if @p id is unknown. */
DS_API const char *ds_wastegate_value_name(int id);
/** Unit of a wastegate value as text, e.g. "kg/s" ("1" for a dimensionless
 * value).  (Since 0.2.)
 * @param id  a ::ds_wastegate_value_id.
 * @return a static string; NULL if @p id is unknown. */
DS_API const char *ds_wastegate_value_unit(int id);

/** Message of the last failed call on @p wg ("" if none). */
DS_API const char *ds_wastegate_last_error(const ds_wastegate *wg);

#ifdef __cplusplus
}
#endif

#endif
