/**
 * @file manifold.h
 * @brief Gas plenums that cylinder valves connect to.
 *
 * A manifold is a gas volume that valves, compressors, turbines and
 * wastegates connect to.  Two kinds, wired with the same calls:
 * - prescribed: pressure, temperature and composition are inputs set by the
 *   caller, of infinite capacity (the paper's intake manifold and exhaust
 *   port, and the ambient);
 * - plenum: a filling-and-emptying volume whose mass, composition and
 *   temperature are states of the engine's ODE system (mass and energy
 *   balance of all connected flows, optional wall heat loss).  An engine
 *   finds the plenums through its cylinders' and turbochargers' connections.
 */
#ifndef DIESELSIM_MANIFOLD_H
#define DIESELSIM_MANIFOLD_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A manifold (opaque handle; reference-counted). */
typedef struct ds_manifold ds_manifold;

/** Kinds of manifold.  Values are fixed; new kinds may be added. */
typedef enum ds_manifold_kind {
    DS_MANIFOLD_PRESCRIBED = 0, /**< state set by the caller, infinite capacity */
    DS_MANIFOLD_PLENUM = 1 /**< filling-and-emptying volume (needs ds_manifold_set_volume) */
} ds_manifold_kind;

/**
 * Create a manifold; for a plenum the state given is its initial state
 * (set its volume with ds_manifold_set_volume() before ds_engine_start()).
 * The context is referenced.
 * @param[out] out     receives the new manifold; NULL on failure.
 * @param ctx          the context; receives the error message.
 * @param kind         a ::ds_manifold_kind.
 * @param pressure     [Pa] (1e3..1e8).
 * @param temperature  [K] (200..3000).
 * @param burned_far   burned-fuel/air mass ratio [-] (0..0.2; 0 for fresh air).
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID (the message names the
 *         argument) or ::DS_ERR_NOMEM.
 */
DS_API int ds_manifold_new(ds_manifold **out, ds_context *ctx, int kind, double pressure,
                           double temperature, double burned_far);

/** Drop the caller's reference; NULL is a no-op.  Cylinders connected to it
 * keep their own references. */
DS_API void ds_manifold_free(ds_manifold *m);

/**
 * Set the prescribed state (a boundary condition: allowed during a run,
 * effective at the next advance call), or a plenum's initial state for the
 * next ds_engine_start() (refused while the plenum is part of a started
 * engine: its state is integrated).  On error the state is unchanged.
 * @param m            the manifold.
 * @param pressure     [Pa] (1e3..1e8).
 * @param temperature  [K] (200..3000).
 * @param burned_far   burned-fuel/air mass ratio [-] (0..0.2).
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID or ::DS_ERR_STATE (a
 *         plenum of a started engine).
 */
DS_API int ds_manifold_set_state(ds_manifold *m, double pressure, double temperature,
                                 double burned_far);

/**
 * Set the volume of a plenum.  No default: ds_engine_start() fails with
 * ::DS_ERR_STATE for a plenum without one.  Not allowed while the manifold
 * is part of a started engine.
 * @param m       the manifold; must be a ::DS_MANIFOLD_PLENUM.
 * @param volume  [m^3] (1e-6..10).
 * @return ::DS_OK, ::DS_ERR_NULL, ::DS_ERR_INVALID (out of range, or a
 *         prescribed manifold) or ::DS_ERR_STATE (part of a started engine).
 */
DS_API int ds_manifold_set_volume(ds_manifold *m, double volume);

/**
 * Wall heat loss of a plenum: heat into the gas
 * Q = @p conductance x (@p wall_temperature - T).  Default none (conductance 0).
 * A boundary condition: allowed during a run.
 * @param m                 the manifold; must be a ::DS_MANIFOLD_PLENUM.
 * @param conductance       [W/K] (0..1e6; 0 = adiabatic).
 * @param wall_temperature  [K] (200..2000).
 * @return ::DS_OK, ::DS_ERR_NULL or ::DS_ERR_INVALID (out of range, or a
 *         prescribed manifold).
 */
DS_API int ds_manifold_set_wall(ds_manifold *m, double conductance, double wall_temperature);

/** Instantaneous manifold quantities. Values are fixed; new may be added. */
typedef enum ds_manifold_value_id {
    DS_MV_PRESSURE = 0,    /**< [Pa] */
    DS_MV_TEMPERATURE = 1, /**< [K] */
    DS_MV_BURNED_FAR = 2,  /**< [-] */
    DS_MV_MASS = 3,        /**< gas mass of a plenum [kg] (0 for prescribed) */
    DS_MV_VALUE_COUNT = 4  /**< number of values in this version */
} ds_manifold_value_id;

/**
 * Read an instantaneous value: a prescribed manifold's set state, a
 * plenum's state at the engine's last accepted step (before its first run:
 * the state given to ds_manifold_new(), mass 0).
 * @param m         the manifold.
 * @param id        a ::ds_manifold_value_id.
 * @param[out] out  receives the value in the unit of @p id.
 * @return ::DS_OK, ::DS_ERR_NULL or ::DS_ERR_UNKNOWN_NAME (@p id).
 */
DS_API int ds_manifold_value(const ds_manifold *m, int id, double *out);
/** Stable snake_case name of a manifold value, e.g. "pressure".  (Since 0.2.)
 * @param id  a ::ds_manifold_value_id.
 * @return a static string; NULL if @p id is unknown. */
DS_API const char *ds_manifold_value_name(int id);
/** Unit of a manifold value as text, e.g. "Pa" ("1" for a dimensionless
 * value).  (Since 0.2.)
 * @param id  a ::ds_manifold_value_id.
 * @return a static string; NULL if @p id is unknown. */
DS_API const char *ds_manifold_value_unit(int id);

/**
 * Read the present state (as ds_manifold_value()).  Any out-pointer may
 * be NULL.
 * @param m                 the manifold.
 * @param[out] pressure     [Pa].
 * @param[out] temperature  [K].
 * @param[out] burned_far   burned-fuel/air mass ratio [-].
 * @return ::DS_OK or ::DS_ERR_NULL (@p m).
 */
DS_API int ds_manifold_get_state(const ds_manifold *m, double *pressure, double *temperature,
                                 double *burned_far);

/** Message of the last failed call on @p m ("" if none; "invalid handle" for NULL). */
DS_API const char *ds_manifold_last_error(const ds_manifold *m);

#ifdef __cplusplus
}
#endif

#endif
