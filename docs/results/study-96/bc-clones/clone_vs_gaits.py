import csv, math, sys, glob, os
D=sys.argv[1] if len(sys.argv) > 1 else '.'
def load(p):
    rows=list(csv.DictReader(open(p)))
    return [[float(r['action_%d'%j]) for j in range(4)] for r in rows]
idx=[l.split()[0] for l in open(f'{D}/best8.txt')]
gaits={i:load(f'{D}/gait{i}.csv') for i in idx if os.path.exists(f'{D}/gait{i}.csv')}
n=min(len(a) for a in gaits.values())
mean=[[sum(g[t][j] for g in gaits.values())/len(gaits) for j in range(4)] for t in range(n)]
def rms(a, t0, t1, j): return math.sqrt(sum(a[t][j]**2 for t in range(t0,t1))/(t1-t0))
def corr(a,b,t0,t1,j):
    ma=sum(a[t][j] for t in range(t0,t1))/(t1-t0); mb=sum(b[t][j] for t in range(t0,t1))/(t1-t0)
    sab=sum((a[t][j]-ma)*(b[t][j]-mb) for t in range(t0,t1)); sa=math.sqrt(sum((a[t][j]-ma)**2 for t in range(t0,t1))); sb=math.sqrt(sum((b[t][j]-mb)**2 for t in range(t0,t1)))
    return sab/(sa*sb) if sa>0 and sb>0 else float('nan')
print(f"{len(gaits)} gaits, {n} steps")
for name in ['clone7','clone20']:
    c=load(f'{D}/{name}.csv')
    for (t0,t1) in [(0,10),(10,50),(50,200)]:
        t1=min(t1,len(c),n)
        line=f"{name} steps {t0}-{t1}:"
        for j in range(4):
            gr=sum(rms(g,t0,t1,j) for g in gaits.values())/len(gaits)
            line+=f" | j{j} rms clone {rms(c,t0,t1,j):.4f} gaits {gr:.4f} mean-of-gaits {rms(mean,t0,t1,j):.4f} corr(clone,mean) {corr(c,mean,t0,t1,j):+.2f}"
            best=max(gaits, key=lambda i: corr(c,gaits[i],t0,t1,j))
            line+=f" best {best} {corr(c,gaits[best],t0,t1,j):+.2f}"
        print(line)
print("dominant angular frequency per joint over steps 50-200 (rad per unit time, from a DFT peak)")
def peak(a,j,t0=50,t1=200):
    x=[a[t][j] for t in range(t0,t1)]; m=sum(x)/len(x); x=[v-m for v in x]
    best=(0,0)
    for k in range(1,400):
        w=k*0.1
        c=sum(x[i]*math.cos(w*0.01*i) for i in range(len(x))); s=sum(x[i]*math.sin(w*0.01*i) for i in range(len(x)))
        p=c*c+s*s
        if p>best[0]: best=(p,w)
    return best[1]
for name in ['clone7','clone20']:
    c=load(f'{D}/{name}.csv'); print(name, [round(peak(c,j),1) for j in range(4)])
for i,g in gaits.items(): print('gait',i, [round(peak(g,j),1) for j in range(4)])
