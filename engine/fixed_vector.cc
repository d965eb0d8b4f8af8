// Every operation below mirrors the same-named one in SUNDIALS 6.4.1's
// src/nvector/serial/nvector_serial.c, special cases and order of arithmetic included (Debian's
// source package; both built with -ffp-contract=off), so results are bitwise those of the serial
// vector. The fused and vector-array operations that CVODES calls on every step
// (N_VLinearCombination, N_VScaleAddMulti, N_VScaleVectorArray) are not the serial vector's own
// (which it leaves disabled by default) but SUNDIALS' generic fallbacks of
// src/sundials/sundials_nvector.c inlined: the same single-vector operations in the same order,
// without a call through the ops table per vector. Results are therefore bitwise those of the
// serial vector with its default (fallback) operations, aliasing included.
#include "engine/fixed_vector.h"

#include <cfloat>
#include <cmath>
#include <new>

#include "engine/core/model.h"

namespace perch {
namespace {

static_assert(kFixedVectorLength == static_cast<int>(kStateSize), "the fixed vector holds engine/core/model.h's state");
constexpr int N = kFixedVectorLength;

struct FixedContent {
  sunrealtype* data = nullptr;  // points at storage, or where N_VSetArrayPointer put it
  sunrealtype storage[N];
};

FixedContent* Content(N_Vector v) { return static_cast<FixedContent*>(v->content); }
sunrealtype* Data(N_Vector v) { return Content(v)->data; }

double Sqrt(double x) { return x <= 0.0 ? 0.0 : std::sqrt(x); }  // SUNRsqrt

N_Vector_ID GetVectorId(N_Vector) { return SUNDIALS_NVEC_SERIAL; }  // see fixed_vector.h

void Destroy(N_Vector v) {
  if (v == nullptr) return;
  delete Content(v);
  v->content = nullptr;
  N_VFreeEmpty(v);
}

N_Vector CloneEmpty(N_Vector w) {
  if (w == nullptr) return nullptr;
  N_Vector v = N_VNewEmpty(w->sunctx);
  if (v == nullptr) return nullptr;
  if (N_VCopyOps(w, v) != 0) {
    N_VFreeEmpty(v);
    return nullptr;
  }
  auto* content = new (std::nothrow) FixedContent;
  if (content == nullptr) {
    N_VFreeEmpty(v);
    return nullptr;
  }
  v->content = content;  // data stays nullptr, as the serial vector's empty clone
  return v;
}

N_Vector Clone(N_Vector w) {
  N_Vector v = CloneEmpty(w);
  if (v != nullptr) Content(v)->data = Content(v)->storage;
  return v;
}

void Space(N_Vector, sunindextype* lrw, sunindextype* liw) {
  *lrw = N;
  *liw = 1;
}
sunrealtype* GetArrayPointer(N_Vector v) { return Data(v); }
void SetArrayPointer(sunrealtype* data, N_Vector v) { Content(v)->data = data; }
sunindextype GetLength(N_Vector) { return N; }

// The serial vector's private helpers.
void Copy(const sunrealtype* x, sunrealtype* z) { for (int i = 0; i < N; ++i) z[i] = x[i]; }
void Sum(const sunrealtype* x, const sunrealtype* y, sunrealtype* z) { for (int i = 0; i < N; ++i) z[i] = x[i] + y[i]; }
void Diff(const sunrealtype* x, const sunrealtype* y, sunrealtype* z) { for (int i = 0; i < N; ++i) z[i] = x[i] - y[i]; }
void Neg(const sunrealtype* x, sunrealtype* z) { for (int i = 0; i < N; ++i) z[i] = -x[i]; }
void ScaleSum(sunrealtype c, const sunrealtype* x, const sunrealtype* y, sunrealtype* z) {
  for (int i = 0; i < N; ++i) z[i] = c * (x[i] + y[i]);
}
void ScaleDiff(sunrealtype c, const sunrealtype* x, const sunrealtype* y, sunrealtype* z) {
  for (int i = 0; i < N; ++i) z[i] = c * (x[i] - y[i]);
}
void Lin1(sunrealtype a, const sunrealtype* x, const sunrealtype* y, sunrealtype* z) {
  for (int i = 0; i < N; ++i) z[i] = (a * x[i]) + y[i];
}
void Lin2(sunrealtype a, const sunrealtype* x, const sunrealtype* y, sunrealtype* z) {
  for (int i = 0; i < N; ++i) z[i] = (a * x[i]) - y[i];
}
void Axpy(sunrealtype a, const sunrealtype* x, sunrealtype* y) {
  if (a == 1.0) {
    for (int i = 0; i < N; ++i) y[i] += x[i];
    return;
  }
  if (a == -1.0) {
    for (int i = 0; i < N; ++i) y[i] -= x[i];
    return;
  }
  for (int i = 0; i < N; ++i) y[i] += a * x[i];
}

void LinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return Axpy(a, Data(x), Data(y));
  if (a == 1.0 && z == x) return Axpy(b, Data(y), Data(x));
  if (a == 1.0 && b == 1.0) return Sum(Data(x), Data(y), Data(z));
  bool test;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {
    N_Vector v1 = test ? y : x;
    N_Vector v2 = test ? x : y;
    return Diff(Data(v2), Data(v1), Data(z));
  }
  if ((test = (a == 1.0)) || b == 1.0) {
    const sunrealtype c = test ? b : a;
    N_Vector v1 = test ? y : x;
    N_Vector v2 = test ? x : y;
    return Lin1(c, Data(v1), Data(v2), Data(z));
  }
  if ((test = (a == -1.0)) || b == -1.0) {
    const sunrealtype c = test ? b : a;
    N_Vector v1 = test ? y : x;
    N_Vector v2 = test ? x : y;
    return Lin2(c, Data(v1), Data(v2), Data(z));
  }
  if (a == b) return ScaleSum(a, Data(x), Data(y), Data(z));
  if (a == -b) return ScaleDiff(a, Data(x), Data(y), Data(z));
  const sunrealtype* xd = Data(x);
  const sunrealtype* yd = Data(y);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void Const(sunrealtype c, N_Vector z) {
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = c;
}
void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] * yd[i];
}
void Div(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] / yd[i];
}
void Scale(sunrealtype c, N_Vector x, N_Vector z) {
  if (z == x) {
    sunrealtype* xd = Data(x);
    for (int i = 0; i < N; ++i) xd[i] *= c;
    return;
  }
  if (c == 1.0) return Copy(Data(x), Data(z));
  if (c == -1.0) return Neg(Data(x), Data(z));
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
}
void Abs(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = std::fabs(xd[i]);
}
void Inv(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = 1.0 / xd[i];
}
void AddConst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] + b;
}
sunrealtype DotProd(N_Vector x, N_Vector y) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype sum = 0.0;
  for (int i = 0; i < N; ++i) sum += xd[i] * yd[i];
  return sum;
}
sunrealtype MaxNorm(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype max = 0.0;
  for (int i = 0; i < N; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}
sunrealtype WSqrSumLocal(N_Vector x, N_Vector w) {
  const sunrealtype *xd = Data(x), *wd = Data(w);
  sunrealtype sum = 0.0;
  for (int i = 0; i < N; ++i) {
    const sunrealtype prodi = xd[i] * wd[i];
    sum += prodi * prodi;
  }
  return sum;
}
sunrealtype WrmsNorm(N_Vector x, N_Vector w) { return Sqrt(WSqrSumLocal(x, w) / N); }
sunrealtype WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {
  const sunrealtype *xd = Data(x), *wd = Data(w), *idd = Data(id);
  sunrealtype sum = 0.0;
  for (int i = 0; i < N; ++i) {
    if (idd[i] > 0.0) {
      const sunrealtype prodi = xd[i] * wd[i];
      sum += prodi * prodi;
    }
  }
  return sum;
}
sunrealtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) { return Sqrt(WSqrSumMaskLocal(x, w, id) / N); }
sunrealtype Min(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype min = xd[0];
  for (int i = 1; i < N; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}
sunrealtype WL2Norm(N_Vector x, N_Vector w) { return Sqrt(WSqrSumLocal(x, w)); }
sunrealtype L1Norm(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype sum = 0.0;
  for (int i = 0; i < N; ++i) sum += std::fabs(xd[i]);
  return sum;
}
void Compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (int i = 0; i < N; ++i) zd[i] = (std::fabs(xd[i]) >= c) ? 1.0 : 0.0;
}
sunbooleantype InvTest(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  sunbooleantype no_zero_found = SUNTRUE;
  for (int i = 0; i < N; ++i) {
    if (xd[i] == 0.0) {
      no_zero_found = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero_found;
}
sunbooleantype ConstrMask(N_Vector c, N_Vector x, N_Vector m) {
  const sunrealtype *cd = Data(c), *xd = Data(x);
  sunrealtype* md = Data(m);
  sunrealtype temp = 0.0;
  for (int i = 0; i < N; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    const bool violated = (std::fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
                          (std::fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0);
    if (violated) temp = md[i] = 1.0;
  }
  return temp == 1.0 ? SUNFALSE : SUNTRUE;
}
sunrealtype MinQuotient(N_Vector num, N_Vector denom) {
  const sunrealtype *nd = Data(num), *dd = Data(denom);
  bool not_even_once = true;
  sunrealtype min = DBL_MAX;
  for (int i = 0; i < N; ++i) {
    if (dd[i] == 0.0) continue;
    if (!not_even_once) {
      const sunrealtype q = nd[i] / dd[i];
      min = min < q ? min : q;  // SUNMIN(min, q)
    } else {
      min = nd[i] / dd[i];
      not_even_once = false;
    }
  }
  return min;
}

// The fallbacks of sundials_nvector.c, one vector after the other as there (so an output that is
// also an input is read as the fallback reads it). SUNDIALS' fused operations return 0 on success.
int LinearCombination(int nvec, sunrealtype* c, N_Vector* x, N_Vector z) {
  Scale(c[0], x[0], z);
  for (int i = 1; i < nvec; ++i) LinearSum(c[i], x[i], 1.0, z, z);
  return 0;
}
int ScaleAddMulti(int nvec, sunrealtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  for (int i = 0; i < nvec; ++i) LinearSum(a[i], x, 1.0, y[i], z[i]);
  return 0;
}
int ScaleVectorArray(int nvec, sunrealtype* c, N_Vector* x, N_Vector* z) {
  for (int i = 0; i < nvec; ++i) Scale(c[i], x[i], z[i]);
  return 0;
}

}  // namespace

N_Vector NewFixedVector(SUNContext context) {
  N_Vector v = N_VNewEmpty(context);
  if (v == nullptr) return nullptr;
  N_Vector_Ops ops = v->ops;
  ops->nvgetvectorid = GetVectorId;
  ops->nvclone = Clone;
  ops->nvcloneempty = CloneEmpty;
  ops->nvdestroy = Destroy;
  ops->nvspace = Space;
  ops->nvgetarraypointer = GetArrayPointer;
  ops->nvsetarraypointer = SetArrayPointer;
  ops->nvgetlength = GetLength;
  ops->nvgetlocallength = GetLength;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvdotprod = DotProd;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnormmask = WrmsNormMask;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvmin = Min;
  ops->nvwl2norm = WL2Norm;
  ops->nvl1norm = L1Norm;
  ops->nvcompare = Compare;
  ops->nvinvtest = InvTest;
  ops->nvconstrmask = ConstrMask;
  ops->nvminquotient = MinQuotient;
  ops->nvdotprodlocal = DotProd;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvminlocal = Min;
  ops->nvl1normlocal = L1Norm;
  ops->nvinvtestlocal = InvTest;
  ops->nvconstrmasklocal = ConstrMask;
  ops->nvminquotientlocal = MinQuotient;
  ops->nvwsqrsumlocal = WSqrSumLocal;
  ops->nvwsqrsummasklocal = WSqrSumMaskLocal;
  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvscalevectorarray = ScaleVectorArray;
  auto* content = new (std::nothrow) FixedContent;
  if (content == nullptr) {
    N_VFreeEmpty(v);
    return nullptr;
  }
  content->data = content->storage;
  v->content = content;
  return v;
}

bool IsFixedVector(N_Vector v) { return v != nullptr && v->ops != nullptr && v->ops->nvclone == Clone; }

}  // namespace perch
