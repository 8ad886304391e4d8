// TearClothWorld.cs - one Context shared by many TearClothBehaviours, whose
// cloths it steps together in one call every FixedUpdate
// (Context.Step(dt, cloths), tc_context_step_cloths): on CUDA the small
// cloths' frames run as one launch with one host wait, on the CPU one cloth a
// worker thread. Each cloth ends each step exactly as its own step would, so
// a behaviour shows the same motion with a world as without one.
//
// Only the behaviours that are active and enabled step; a disabled one keeps
// its cloth as it is. A cloth whose step fails (it diverged and was put back,
// or the device was lost) is logged and its behaviour disabled, as a
// behaviour stepping alone does; the others go on.
//
// Threading: Unity's main thread only, like the behaviours (the C API's
// one-thread-per-context rule).
using System;
using System.Collections.Generic;
using UnityEngine;

namespace TearCloth
{
    /// <summary>A shared Context for the TearClothBehaviours that name it as their
    /// World, stepping all their cloths in one call per FixedUpdate.</summary>
    [AddComponentMenu("TearCloth/TearCloth World")]
    [DisallowMultipleComponent]
    public sealed class TearClothWorld : MonoBehaviour
    {
        [SerializeField, Tooltip("Auto: CUDA when a usable device is present, else CPU. Used for every " +
                                 "cloth of this world (the behaviours' own Backend is then ignored).")]
        private Backend backend = Backend.Auto;

        [SerializeField, Min(0), Tooltip("CPU backend worker threads; 0 = all hardware threads.")]
        private int cpuThreads = 0;

        private Context _context;
        private readonly List<TearClothBehaviour> _members = new List<TearClothBehaviour>();
        private Cloth[] _stepping = new Cloth[8];
        private TearClothBehaviour[] _steppingOwners = new TearClothBehaviour[8];

        public Backend Backend { get { return backend; } set { backend = value; } }
        public int CpuThreads { get { return cpuThreads; } set { cpuThreads = value; } }

        /// <summary>The shared context, made on first use (a behaviour's Awake may come
        /// before this component's); throws as Context's constructor does (a missing
        /// native library, no CUDA device for Backend.Cuda).</summary>
        public Context Context
        {
            get
            {
                if (_context == null || _context.IsDisposed)
                    _context = new Context(backend, (uint)Math.Max(0, cpuThreads));
                return _context;
            }
        }

        /// <summary>How many behaviours have their cloth in this world.</summary>
        public int MemberCount { get { return _members.Count; } }

        internal void Join(TearClothBehaviour member)
        {
            if (!_members.Contains(member)) _members.Add(member);
        }

        internal void Leave(TearClothBehaviour member)
        {
            _members.Remove(member);
        }

        private void FixedUpdate()
        {
            if (_context == null || _context.IsDisposed) return;
            int n = 0;
            foreach (TearClothBehaviour m in _members)
            {
                Cloth c = m.Cloth;
                if (c == null || !m.isActiveAndEnabled) continue;
                if (n == _stepping.Length)
                {
                    Array.Resize(ref _stepping, 2 * n);
                    Array.Resize(ref _steppingOwners, 2 * n);
                }
                _stepping[n] = c;
                _steppingOwners[n] = m;
                ++n;
            }
            if (n == 0) return;
            try
            {
                _context.Step(Time.fixedDeltaTime, new ReadOnlySpan<Cloth>(_stepping, 0, n));
            }
            catch (TearClothException e)
            {
                // The others stepped; each failed cloth is as it was before
                // this step and would fail the same way every step after it.
                for (int i = 0; i < n; ++i)
                    if (_stepping[i].LastStepStatus != Status.Ok) _steppingOwners[i].StopAfterFailedStep(e);
            }
            finally
            {
                Array.Clear(_stepping, 0, n);
                Array.Clear(_steppingOwners, 0, n);
            }
        }

        // A member outliving its world loses its cloth (the context goes) and
        // stops; in a scene's teardown the members' own OnDestroy comes before
        // or after this one, and either order releases everything once.
        private void OnDestroy()
        {
            foreach (TearClothBehaviour m in _members.ToArray()) m.WorldDestroyed();
            if (_context != null)
            {
                _context.Dispose();
                _context = null;
            }
            _members.Clear();
        }
    }
}
