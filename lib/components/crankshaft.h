/* The crankshaft component: the engine speed as a state, from the sum of
 * the cylinders' torques at their own crank angles, friction at the
 * instantaneous speed and the drivetrain's load (paper section III):
 *
 *   (I_e + I_L + sum j_i) alpha = sum (T_gas,i - k_i omega^2) - T_f - T_L
 *
 * where j_i = m_rec x'^2 and k_i = m_rec x' x'' carry the reciprocating
 * inertia exactly (the alpha part of each cylinder's inertia torque is
 * moved to the left-hand side), and d(omega)/d(theta) = alpha/omega. */
#ifndef DS_COMPONENTS_CRANKSHAFT_H
#define DS_COMPONENTS_CRANKSHAFT_H

#include "dieselsim/engine.h"
#include "component.h"
#include "core/extremum.h"

enum ds_crankshaft_state {
    DS_CS_OMEGA = 0,     /* crankshaft speed [rad/s] */
    DS_CS_WORK_IND = 1,  /* integral of the summed cylinder torque [J], per engine cycle */
    DS_CS_WORK_FRIC = 2, /* integral of friction torque [J] */
    DS_CS_WORK_LOAD = 3, /* integral of load torque [J] */
    DS_CS_STATE_COUNT = 4
};

typedef struct ds_crankshaft {
    ds_error err;
    ds_cylinder **cyl; /* borrowed from the engine */
    int n;
    ds_drivetrain *dt;
    double *alpha_out; /* where the system keeps alpha for the signals */
    double omega0;     /* initial speed [rad/s] */
    double stall_omega;
    double stall_rpm, overspeed_rpm; /* the limits as set [rpm], for messages */
    double overspeed_omega;
    double work_scale; /* [J] */
    /* scratch of the last evaluation */
    double t_ind, t_fric, t_load, alpha;
    /* the engine cycle in progress */
    int started;
    long cycles;
    double t_start, fuel_start;
    ds_extremum omega; /* speed extremes over the cycle */
    double result[DS_EC_VALUE_COUNT];
    int have_result;
} ds_crankshaft;

extern const ds_component_ops ds_crankshaft_ops;

/* Fuel injected by all cylinders since the run began [kg]. */
double ds_crankshaft_fuel_injected(const ds_crankshaft *cs);

#endif
