// Light / dark theme: the user's stored choice wins, else the system's prefers-color-scheme.

export type Theme = 'light' | 'dark';
export const THEME_KEY = 'nonobtuse.theme';

export interface StorageLike {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export function storedTheme(storage: StorageLike | undefined): Theme | undefined {
  try {
    const v = storage?.getItem(THEME_KEY);
    return v === 'light' || v === 'dark' ? v : undefined;
  } catch {
    return undefined; // storage disabled
  }
}

export function initialTheme(storage: StorageLike | undefined, systemDark: boolean): Theme {
  return storedTheme(storage) ?? (systemDark ? 'dark' : 'light');
}

export function saveTheme(storage: StorageLike | undefined, theme: Theme): void {
  try {
    storage?.setItem(THEME_KEY, theme);
  } catch {
    // storage disabled or full: the theme still applies to this page
  }
}

export function otherTheme(t: Theme): Theme {
  return t === 'dark' ? 'light' : 'dark';
}
