#!/usr/bin/python3
"""Labels every name the reader places, on rounds of testers' texts.

    bench/label_names.py [--cli build/bin/hyselam] ROUND_DIR... > names.json

Each round directory is one `language_round floors` made and the testers
filled (texts.json, floors.json). Every text is parsed offline (`hyselam
--json parse`), and each place of the parse is labelled against the
text's facts: "right" (a room's name on its slot), "shift" (a room's name
on another slot), "alias" (the room's other name taken for a name),
"partial" (a part or more of a name), or "junk" (no room's name at all).
Prints a JSON list of the labelled places, and the counts per label on
stderr. This is how the forms that tell junk from names (lower case among
title case, a number alone) were measured; see docs/benchmarks.md.
"""
import argparse
import json
import re
import subprocess
import sys
from collections import Counter
from concurrent.futures import ThreadPoolExecutor


def norm(name):
    name = name.lower().replace('\u2019', "'")
    name = re.sub(r"^(the|a|an)\s+", '', name)
    return re.sub(r"[^a-z0-9&'./-]+", ' ', name).strip()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--cli', default='build/bin/hyselam')
    ap.add_argument('rounds', nargs='+')
    args = ap.parse_args()

    def parse(text):
        out = subprocess.run([args.cli, '--json', 'parse', '--', text],
                             capture_output=True, text=True)
        try:
            return json.loads(out.stdout)
        except ValueError:
            return None

    rows = []
    for directory in args.rounds:
        texts = json.load(open(f'{directory}/texts.json'))
        floors = {f['id']: f for f in json.load(open(f'{directory}/floors.json'))['floors']}
        with ThreadPoolExecutor(4) as pool:
            parsed = list(pool.map(lambda t: parse(t['text']), texts))
        for text, result in zip(texts, parsed):
            if result is None:
                continue
            count = Counter(room['slot'][0] for room in floors[text['floor']]['rooms'])
            names = {norm(v): k for k, v in text['names'].items()}
            alias = norm(text['alias']['alias']) if text.get('alias') else None
            for place in result.get('description', {}).get('places', []):
                direction = place.get('direction', '')
                side = 'L' if direction.endswith('LEFT') else 'R' if direction.endswith('RIGHT') else ''
                order = place.get('order', 0)
                slot = None
                if side and order:
                    slot = f'{side}{order if order > 0 else count[side] + 1 + order}'
                n = norm(place['name'])
                if n in names:
                    label = 'right' if names[n] == slot else 'shift'
                elif alias and n == alias:
                    label = 'alias'
                elif n and any(n in m or m in n for m in names):
                    label = 'partial'
                else:
                    label = 'junk'
                rows.append({'id': text['id'], 'name': place['name'], 'slot': slot,
                             'label': label, 'likelihood': place.get('nameLikelihood', 0),
                             'aliases': place.get('aliases', []), 'span': place.get('span', {}),
                             'true': text['names'].get(slot) if slot else None})
    json.dump(rows, sys.stdout, indent=0)
    print(dict(Counter(r['label'] for r in rows)), file=sys.stderr)


if __name__ == '__main__':
    main()
