/* Gas properties on the simulation hot path: frozen air + burned-fuel
 * mixture from precomputed NASA coefficient blocks, plus (optionally) the
 * tabulated dissociation correction above DS_THERMO_T_FROZEN.
 * docs/physics/thermo.md. */
#include <math.h>

#include "dissociation_table.h"
#include "mixture_frozen.h"
#include "thermo.h"

/* Trilinear interpolation of the correction and its gradient. */
static void ds_dissoc_interp(double T, double lnp, double phi, double v[2], double dT[2],
                             double dlnp[2], double dphi[2])
{
    double x = (T - DS_DISS_T0) * (1.0 / DS_DISS_DT);
    double y = (lnp - DS_DISS_LNP0) * (1.0 / DS_DISS_DLNP);
    double deta;
    double z = (ds_dissoc_eta(phi, &deta) - DS_DISS_ETA0) * (1.0 / DS_DISS_DETA);
    /* outside the p and phi ranges the correction is held constant */
    double gy = 1.0 / DS_DISS_DLNP, gz = deta * (1.0 / DS_DISS_DETA);
    if (y < 0.0) {
        y = 0.0;
        gy = 0.0;
    } else if (y > DS_DISS_NP - 1) {
        y = DS_DISS_NP - 1;
        gy = 0.0;
    }
    if (z < 0.0) {
        z = 0.0;
        gz = 0.0;
    } else if (z > DS_DISS_NPHI - 1) {
        z = DS_DISS_NPHI - 1;
        gz = 0.0;
    }
    int i = (int)x, j = (int)y, k = (int)z;
    if (i > DS_DISS_NT - 2) {
        i = DS_DISS_NT - 2;
    }
    if (j > DS_DISS_NP - 2) {
        j = DS_DISS_NP - 2;
    }
    if (k > DS_DISS_NPHI - 2) {
        k = DS_DISS_NPHI - 2;
    }
    const double fx = x - i, fy = y - j, fz = z - k;
    for (int c = 0; c < 2; c++) {
        const double(*t0)[DS_DISS_NPHI][2] = ds_dissoc_table[i];
        const double(*t1)[DS_DISS_NPHI][2] = ds_dissoc_table[i + 1];
        const double c000 = t0[j][k][c], c001 = t0[j][k + 1][c];
        const double c010 = t0[j + 1][k][c], c011 = t0[j + 1][k + 1][c];
        const double c100 = t1[j][k][c], c101 = t1[j][k + 1][c];
        const double c110 = t1[j + 1][k][c], c111 = t1[j + 1][k + 1][c];
        /* along phi */
        const double c00 = c000 + fz * (c001 - c000), c01 = c010 + fz * (c011 - c010);
        const double c10 = c100 + fz * (c101 - c100), c11 = c110 + fz * (c111 - c110);
        /* along ln p */
        const double c0 = c00 + fy * (c01 - c00), c1 = c10 + fy * (c11 - c10);
        v[c] = c0 + fx * (c1 - c0);
        dT[c] = (c1 - c0) * (1.0 / DS_DISS_DT);
        const double e0 = c01 - c00, e1 = c11 - c10; /* ln p differences */
        dlnp[c] = (e0 + fx * (e1 - e0)) * gy;
        const double d00 = c001 - c000, d01 = c011 - c010;
        const double d10 = c101 - c100, d11 = c111 - c110;
        const double d0 = d00 + fy * (d01 - d00), d1 = d10 + fy * (d11 - d10);
        dphi[c] = (d0 + fx * (d1 - d0)) * gz;
    }
}

int ds_thermo_props(double T, double p, double F, int dissociation, ds_gas_props *out)
{
    int clamps = T < DS_THERMO_T_MIN   ? DS_THERMO_CLAMP_T_LOW
                 : T > DS_THERMO_T_MAX ? DS_THERMO_CLAMP_T_HIGH
                                       : 0;
    const ds_mix_blocks *mb = &ds_mix_blocks_table;
    const double Ru = DS_R_UNIVERSAL;
    const double Tc =
        T < DS_THERMO_T_MIN ? DS_THERMO_T_MIN : (T > DS_THERMO_T_MAX ? DS_THERMO_T_MAX : T);
    if (!(F > 0.0)) {
        F = 0.0;
    } else if (F > 3.0 * DS_FAR_STOIC) {
        F = 3.0 * DS_FAR_STOIC;
        clamps |= DS_THERMO_CLAMP_F;
    }
    const double nf = F * (1.0 / DS_FUEL_M);
    const int rg = F > DS_FAR_STOIC ? DS_MIX_RICH : DS_MIX_LEAN;
    const int r = Tc >= DS_NASA7_TMID;
    double c = 0.0, dc = 0.0;
    if (rg == DS_MIX_RICH) {
        c = ds_mix_rich_co(nf, &dc);
    }
    const double *A = mb->coef[rg][DS_MIX_ALPHA][r];
    const double *B = mb->coef[rg][DS_MIX_BETA][r];
    const double *G = mb->coef[rg][DS_MIX_GAMMA][r];
    /* mixture coefficients (per kg air) and their d/dn_f */
    double a[6], da[6];
    for (int k = 0; k < 6; k++) {
        a[k] = A[k] + nf * B[k] + c * G[k];
        da[k] = B[k] + dc * G[k];
    }
    /* polynomial bases */
    const double T2 = Tc * Tc, T3 = T2 * Tc, T4 = T3 * Tc;
    const double cpb[5] = {1.0, Tc, T2, T3, T4};
    const double hb[6] = {Tc, T2 * 0.5, T3 * (1.0 / 3.0), T4 * 0.25, T4 * Tc * 0.2, 1.0};
    double CP = 0.0, H = 0.0, dH = 0.0;
    for (int k = 0; k < 5; k++) {
        CP += a[k] * cpb[k];
    }
    for (int k = 0; k < 6; k++) {
        H += a[k] * hb[k];
        dH += da[k] * hb[k];
    }
    const double *mo = mb->moles[rg];
    const double N = mo[0] + nf * mo[1] + c * mo[2];
    const double dN = (mo[1] + dc * mo[2]) * (1.0 / DS_FUEL_M);
    dH *= 1.0 / DS_FUEL_M;

    const double inv = 1.0 / (1.0 + F);
    double R = Ru * N * inv;
    double u = Ru * H * inv - R * Tc;
    const double cv_fr = Ru * CP * inv - R;
    double du_dT = cv_fr, du_dp = 0.0, dR_dT = 0.0, dR_dp = 0.0;
    double du_dF = (Ru * (dH - dN * Tc) - u) * inv;
    double dR_dF = (Ru * dN - R) * inv;

    if (dissociation && Tc > DS_DISS_T0) {
        double v[2], gT[2], gp[2], gphi[2];
        const double lnp = p > 0.0 ? log(p) : DS_DISS_LNP0;
        ds_dissoc_interp(Tc, lnp, F * (1.0 / DS_FAR_STOIC), v, gT, gp, gphi);
        const double pinv = p > 0.0 ? 1.0 / p : 0.0;
        u += v[0];
        R += v[1];
        du_dT += gT[0];
        dR_dT = gT[1];
        du_dp = gp[0] * pinv;
        dR_dp = gp[1] * pinv;
        /* d/dF: the phi gradient is zero once F is clamped to 3 F_s */
        du_dF += gphi[0] * (1.0 / DS_FAR_STOIC);
        dR_dF += gphi[1] * (1.0 / DS_FAR_STOIC);
    }
    if (T != Tc) {
        /* outside [200, 4000] K: cv, R held at the limit, u continued linearly */
        u += du_dT * (T - Tc);
        dR_dT = 0.0;
    }
    out->R = R;
    out->u = u;
    out->h = u + R * T;
    out->cv = du_dT;
    out->cp = du_dT + R + T * dR_dT;
    out->gamma = out->cp / out->cv;
    out->du_dT = du_dT;
    out->du_dp = du_dp;
    out->du_dF = du_dF;
    out->dR_dT = dR_dT;
    out->dR_dp = dR_dp;
    out->dR_dF = dR_dF;
    return clamps;
}
